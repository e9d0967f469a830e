// Every query form of a Scene on one ray list: single rays, packets of 4/8/16, groups
// (coherent and incoherent) and streams, closest hit and occlusion, as one list of answers per
// form, for tests that compare them with brute force or with each other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdpack/packet.hpp"
#include "kdpack/query.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"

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

} // namespace kdpack::test
