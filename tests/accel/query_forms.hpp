// Every query form of a Scene on one ray list: single rays, packets of 4/8/16, groups
// (coherent and incoherent) and streams, closest hit and occlusion, as one list of answers per
// form, for tests that compare them with brute force or with each other.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdpack/packet.hpp"
#include "kdpack/query.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"
#include "scene_test_support.hpp"

namespace kdpack::test {

/// One query form's answers: the closest hit and the occlusion of every ray.
struct Answers {
    std::string form;
    std::vector<Hit> hits;
    std::vector<bool> occluded;
};

template <int W>
inline Answers packet_answers(const Scene& scene, std::span<const Ray> rays, bool group,
                              Coherence coherence) {
    const std::size_t packets = (rays.size() + W - 1) / W;
    std::vector<RayPacket<W>> closest(packets), shadow(packets);
    std::vector<HitPacket<W>> hits(packets);
    std::vector<int> valid(packets * W, 0);
    for (std::size_t m = 0; m < packets; ++m) {
        clear_hits(hits[m]);
        for (int i = 0; i < W; ++i) {
            const std::size_t r = m * W + i;
            set_ray(closest[m], i, r < rays.size() ? rays[r] : Ray{});
            valid[r] = r < rays.size() ? -1 : 0;
        }
    }
    shadow = closest;
    const QueryContext context{nullptr, coherence};
    if (group) {
        scene.intersect<W>(std::span(closest), std::span(hits), valid, context);
        scene.occluded<W>(std::span(shadow), valid, context);
    } else {
        for (std::size_t m = 0; m < packets; ++m) {
            const std::span<const int, W> lanes(valid.data() + m * W, W);
            scene.intersect<W>(closest[m], hits[m], lanes, context);
            scene.occluded<W>(shadow[m], lanes, context);
        }
    }
    Answers out;
    out.form = (group ? (coherence == Coherence::coherent ? "coherent group of " : "group of ")
                      : "packet of ") +
               std::to_string(W);
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const std::size_t m = r / W;
        const int i = static_cast<int>(r % W);
        out.hits.push_back(hits[m].prim_id[i] == kInvalidPrim ? Hit{}
                                                              : hit_at(closest[m], hits[m], i));
        out.occluded.push_back(shadow[m].tfar[i] == -kInfinity);
    }
    return out;
}

/// Every query form's answers on `scene`.
inline std::vector<Answers> all_answers(const Scene& scene, std::span<const Ray> rays) {
    std::vector<Answers> out;
    Answers single{"single ray", {}, {}};
    for (const Ray& ray : rays) {
        Ray traced = ray;
        Hit hit;
        scene.intersect(traced, hit);
        single.hits.push_back(hit);
        single.occluded.push_back(scene.occluded(ray));
    }
    out.push_back(single);
    for (const bool group : {false, true}) {
        for (const Coherence c : {Coherence::coherent, Coherence::incoherent}) {
            if (!group && c == Coherence::incoherent) continue;
            out.push_back(packet_answers<4>(scene, rays, group, c));
            out.push_back(packet_answers<8>(scene, rays, group, c));
            out.push_back(packet_answers<16>(scene, rays, group, c));
        }
    }
    Answers stream{"stream", std::vector<Hit>(rays.size()), {}};
    std::vector<std::uint8_t> occluded(rays.size());
    scene.intersect(rays, stream.hits);
    scene.occluded(rays, occluded);
    for (const std::uint8_t o : occluded)
        stream.occluded.push_back(o != 0);
    out.push_back(stream);
    return out;
}

/// Calls check(answers, where) with every query form's answers on Scene(list) forced to each
/// runnable ISA, with the projection and the watertight triangle test.
template <class Check>
void for_every_form(std::span<const SceneGeometry> list, std::span<const Ray> rays,
                    const std::string& label, const Check& check) {
    for (const Isa isa : runnable_isas()) {
        for (const bool watertight : {false, true}) {
            SceneOptions options;
            options.isa = isa;
            options.watertight = watertight;
            const Scene scene(list, options);
            const std::string where = label + ", " + std::string(isa_name(isa)) +
                                      (watertight ? ", watertight" : ", projection");
            for (const Answers& answers : all_answers(scene, rays))
                check(answers, where);
        }
    }
}

/// What brute force says about one ray: its closest hit and whether anything is hit.
struct Expected {
    Hit hit;
    bool any = false;
};

/// Checks one query form's answers against brute force: the same occlusion, hit or miss, t
/// within the traversal tests' tolerance, a geometry the ray's mask admits (when `masked`),
/// the same (geom, prim) or else one that hit_near(ray, got, tol) says is hit within tol of
/// got.t (a tie), and normal_ok(ray, got). Returns the number of hits.
template <class HitNear, class NormalOk>
std::size_t expect_brute_force(std::span<const SceneGeometry> list, bool masked,
                               std::span<const Ray> rays, std::span<const Expected> expected,
                               const Answers& answers, const std::string& label,
                               const HitNear& hit_near, const NormalOk& normal_ok) {
    std::size_t failures = 0, hits = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit& got = answers.hits[i];
        const Hit& want = expected[i].hit;
        bool ok = answers.occluded[i] == expected[i].any && got.valid() == want.valid();
        if (ok && got.valid()) {
            ++hits;
            const float tol = 1e-5f * (std::fabs(want.t) + 1e-3f);
            ok = std::fabs(got.t - want.t) <= tol && got.geom < list.size() &&
                 (!masked || (rays[i].mask & list[got.geom].mask) != 0);
            if (ok && (got.geom != want.geom || got.prim != want.prim))
                ok = hit_near(rays[i], got, tol);
            ok = ok && normal_ok(rays[i], got);
        }
        if (!ok && failures++ < 5)
            ADD_FAILURE() << label << ", " << answers.form << ", ray " << i << ": got t=" << got.t
                          << " geom=" << got.geom << " prim=" << got.prim << " Ng=(" << got.Ng.x
                          << "," << got.Ng.y << "," << got.Ng.z
                          << ") occluded=" << answers.occluded[i] << "; brute force t=" << want.t
                          << " geom=" << want.geom << " prim=" << want.prim
                          << " any=" << expected[i].any;
    }
    EXPECT_EQ(failures, 0u) << label << ", " << answers.form;
    return hits;
}

} // namespace kdpack::test
