// Shared checks of the reliability tests: run rays through every query form of a Scene
// (single ray, 4/8/16-wide packets, streams; closest hit and occlusion) on every ISA this
// machine runs, and check that the forms agree and that every reported hit is well formed.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::test {

/// A triangle soup built triangle by triangle (three fresh vertices each), viewed as a mesh.
struct Soup {
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;

    MeshView view() const { return {positions, indices}; }
    void add(Point3 a, Point3 b, Point3 c) {
        for (Point3 p : {a, b, c}) {
            indices.push_back(static_cast<std::uint32_t>(positions.size() / 3));
            positions.insert(positions.end(), {p.x, p.y, p.z});
        }
    }
};

/// What the single-ray queries said about one ray.
struct QueryResult {
    bool hit = false;
    Hit closest;
    bool occluded = false;
};

/// Scalar plus every SIMD ISA this CPU/OS runs.
inline std::vector<Isa> every_isa() {
    std::vector<Isa> out{Isa::scalar};
    for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512})
        if (isa_supported(isa)) out.push_back(isa);
    return out;
}

/// A reported hit is finite with barycentrics in [0, 1] (never NaN).
inline bool well_formed(const Hit& h) {
    return std::isfinite(h.t) && h.u >= 0.0f && h.u <= 1.0f && h.v >= 0.0f && h.v <= 1.0f &&
           h.prim != kInvalidPrim;
}

inline bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

namespace detail {

template <int W>
void check_packets(const Scene& scene, std::span<const Ray> rays,
                   const std::vector<QueryResult>& single, const std::string& label) {
    for (std::size_t first = 0; first < rays.size(); first += W) {
        RayPacket<W> packet{};
        HitPacket<W> hits;
        clear_hits(hits);
        int valid[W];
        for (int i = 0; i < W; ++i) {
            const std::size_t r = first + static_cast<std::size_t>(i);
            // Lanes past the end stay inactive and hold a ray that would hit if traced.
            set_ray(packet, i, r < rays.size() ? rays[r] : Ray::line({}, {1, 0, 0}));
            valid[i] = r < rays.size() ? -1 : 0;
        }
        RayPacket<W> closest = packet, occluded = packet;
        HitPacket<W> closest_hits = hits;
        scene.intersect<W>(closest, closest_hits, valid);
        scene.occluded<W>(occluded, valid);
        for (int i = 0; i < W; ++i) {
            const std::size_t r = first + static_cast<std::size_t>(i);
            const std::string where = label + " packet<" + std::to_string(W) + "> ray " +
                                      std::to_string(r < rays.size() ? r : first + i);
            const Hit h = hit_at(closest, closest_hits, i);
            if (r >= rays.size() || !single[r].hit) {
                EXPECT_EQ(closest_hits.prim_id[i], kInvalidPrim) << where << ": lane written";
                EXPECT_TRUE(same_bits(closest.tfar[i], packet.tfar[i])) << where;
                EXPECT_TRUE(same_bits(occluded.tfar[i], packet.tfar[i])) << where << ": occluded";
                continue;
            }
            EXPECT_TRUE(well_formed(h)) << where << ": t " << h.t << " u " << h.u << " v " << h.v;
            EXPECT_TRUE(same_bits(h.t, single[r].closest.t))
                << where << ": t " << h.t << " vs single ray " << single[r].closest.t;
            EXPECT_EQ(occluded.tfar[i], -kInfinity) << where << ": not occluded";
        }
    }
}

} // namespace detail

/// Traces `rays` through every query form of `scene` and checks, with gtest EXPECTs:
/// single-ray intersect leaves ray and hit untouched on a miss and reports well-formed hits;
/// occluded() agrees with intersect(); every packet width and the streams agree with the
/// single-ray answer (hit/miss and the bits of t); inactive lanes are never written.
/// Returns the single-ray results.
inline std::vector<QueryResult> query_every_form(const Scene& scene, std::span<const Ray> rays,
                                                 const std::string& label) {
    std::vector<QueryResult> single(rays.size());
    for (std::size_t r = 0; r < rays.size(); ++r) {
        Ray ray = rays[r];
        Hit hit;
        single[r].hit = scene.intersect(ray, hit);
        single[r].closest = hit;
        single[r].occluded = scene.occluded(rays[r]);
        const std::string where = label + " ray " + std::to_string(r);
        if (single[r].hit) {
            EXPECT_TRUE(well_formed(hit)) << where << ": t " << hit.t << " u " << hit.u;
            EXPECT_TRUE(same_bits(ray.tmax, hit.t)) << where << ": tmax not set to t";
        } else {
            EXPECT_FALSE(hit.valid()) << where << ": hit written on a miss";
            EXPECT_TRUE(same_bits(ray.tmax, rays[r].tmax)) << where << ": tmax written on a miss";
        }
        EXPECT_EQ(single[r].occluded, single[r].hit) << where << ": occluded != intersect";
    }
    detail::check_packets<4>(scene, rays, single, label);
    detail::check_packets<8>(scene, rays, single, label);
    detail::check_packets<16>(scene, rays, single, label);

    std::vector<Hit> stream(rays.size());
    std::vector<std::uint8_t> stream_occluded(rays.size(), 2);
    scene.intersect(rays, std::span<Hit>(stream));
    scene.occluded(rays, std::span<std::uint8_t>(stream_occluded));
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const std::string where = label + " stream ray " + std::to_string(r);
        EXPECT_EQ(stream[r].valid(), single[r].hit) << where;
        if (single[r].hit) {
            EXPECT_TRUE(well_formed(stream[r])) << where;
            EXPECT_TRUE(same_bits(stream[r].t, single[r].closest.t)) << where;
        }
        EXPECT_EQ(stream_occluded[r], single[r].hit ? 1 : 0) << where << ": occluded";
    }
    return single;
}

/// The scene of `mesh` built for `isa` (otherwise with `options`).
inline Scene scene_for(const MeshView& mesh, Isa isa, SceneOptions options = {}) {
    options.isa = isa;
    return Scene(mesh, options);
}

} // namespace kdpack::test
