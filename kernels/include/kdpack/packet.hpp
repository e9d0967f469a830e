// Ray and hit packets in memory: W rays as structure-of-arrays, laid out exactly like
// Embree 3's RTCRayN / RTCHitN (rtcore_ray.h) so that a renderer can hand either library the
// same buffers (for W = 4, 8, 16 the offsets are static_asserted against Embree in
// tests/simd/packet_layout_test.cpp).
//
// Semantics follow Embree: [tnear, tfar] is the ray's window; a closest hit writes its t into
// tfar and fills Ng, u, v, prim_id and geom_id (inst_id = kInvalidPrim); a miss leaves both
// packets untouched, so the caller initialises prim_id to kInvalidPrim (clear_hits) as Embree
// callers initialise geomID. A lane whose prim_id is valid has a hit at t = tfar; closest-hit
// kernels then only accept hits strictly before it. Scene queries read mask (only in a scene
// where some geometry has a non-default mask: docs/api.md, "Geometries") and ignore time, id
// and flags. The bare triangle kernels (kdpack/kernels.hpp) write geom_id = 0 and leave Ng.
// The register form used inside kernels is kdpack/simd/packet.hpp.
#pragma once

#include <cstdint>

#include "kdpack/ray.hpp"

namespace kdpack {

/// W rays, field order and alignment of Embree's RTCRayW.
template <int W>
struct alignas(4 * W) RayPacket {
    static_assert(W == 4 || W == 8 || W == 16, "packets are 4, 8 or 16 wide");
    static constexpr int width = W;
    float org_x[W], org_y[W], org_z[W];
    float tnear[W]; ///< window start (Ray::tmin)
    float dir_x[W], dir_y[W], dir_z[W];
    float time[W]; ///< ignored by kdpack (motion blur in Embree)
    float tfar[W]; ///< window end (Ray::tmax); set to the hit distance by closest-hit kernels
    std::uint32_t mask[W];         ///< Embree's ray mask (Ray::mask)
    std::uint32_t id[W], flags[W]; ///< ignored by kdpack, kept for Embree layout
};

/// W hits, field order and alignment of Embree's RTCHitW (one instance level).
template <int W>
struct alignas(4 * W) HitPacket {
    static_assert(W == 4 || W == 8 || W == 16, "packets are 4, 8 or 16 wide");
    static constexpr int width = W;
    float Ng_x[W], Ng_y[W], Ng_z[W]; ///< Embree's unnormalised (v1 - v0) x (v2 - v0) (Hit::Ng)
    float u[W], v[W];                ///< barycentric weights of vertices B and C
    std::uint32_t prim_id[W];        ///< kInvalidPrim: no hit; else the index in its geometry
    std::uint32_t geom_id[W];        ///< the geometry's index in the Scene (Hit::geom)
    std::uint32_t inst_id[W];        ///< kInvalidPrim (no instancing)
};

/// W entry/exit ranges (the convex-primitive contract per lane); an empty lane holds
/// Interval{} = [+inf, -inf].
template <int W>
struct alignas(4 * W) IntervalPacket {
    float enter[W], exit[W];
};

static_assert(sizeof(RayPacket<8>) == sizeof(float) * 12 * 8 && alignof(RayPacket<8>) == 32);
static_assert(sizeof(HitPacket<8>) == sizeof(float) * 8 * 8 && alignof(HitPacket<8>) == 32);
static_assert(sizeof(RayPacket<16>) == sizeof(float) * 12 * 16 && alignof(RayPacket<16>) == 64);
static_assert(sizeof(RayPacket<4>) == sizeof(float) * 12 * 4 && alignof(RayPacket<4>) == 16);

/// Lane `i` as a Ray (window [tnear, tfar], mask).
template <int W>
constexpr Ray ray_at(const RayPacket<W>& rays, int i) {
    return {{rays.org_x[i], rays.org_y[i], rays.org_z[i]},
            {rays.dir_x[i], rays.dir_y[i], rays.dir_z[i]},
            rays.tnear[i],
            rays.tfar[i],
            rays.mask[i]};
}

/// Writes `ray` into lane `i` (time, id, flags untouched).
template <int W>
constexpr void set_ray(RayPacket<W>& rays, int i, const Ray& ray) {
    rays.org_x[i] = ray.origin.x;
    rays.org_y[i] = ray.origin.y;
    rays.org_z[i] = ray.origin.z;
    rays.dir_x[i] = ray.direction.x;
    rays.dir_y[i] = ray.direction.y;
    rays.dir_z[i] = ray.direction.z;
    rays.tnear[i] = ray.tmin;
    rays.tfar[i] = ray.tmax;
    rays.mask[i] = ray.mask;
}

/// Lane `i`'s current closest hit as a Hit: t = tfar if prim_id is valid, else +inf (no hit
/// yet), so that the scalar rule "accept t <= tmax and t < hit.t" sees the same bounds.
template <int W>
constexpr Hit hit_at(const RayPacket<W>& rays, const HitPacket<W>& hits, int i) {
    const bool valid = hits.prim_id[i] != kInvalidPrim;
    return {valid ? rays.tfar[i] : kInfinity,
            hits.u[i],
            hits.v[i],
            hits.prim_id[i],
            hits.geom_id[i],
            {hits.Ng_x[i], hits.Ng_y[i], hits.Ng_z[i]}};
}

/// Records `hit` in lane `i` the Embree way (t into tfar).
template <int W>
constexpr void set_hit(RayPacket<W>& rays, HitPacket<W>& hits, int i, const Hit& hit) {
    rays.tfar[i] = hit.t;
    hits.Ng_x[i] = hit.Ng.x;
    hits.Ng_y[i] = hit.Ng.y;
    hits.Ng_z[i] = hit.Ng.z;
    hits.u[i] = hit.u;
    hits.v[i] = hit.v;
    hits.prim_id[i] = hit.prim;
    hits.geom_id[i] = hit.geom;
    hits.inst_id[i] = kInvalidPrim;
}

/// Marks every lane as "no hit yet" (prim_id, geom_id, inst_id = kInvalidPrim; Ng, u, v = 0).
template <int W>
constexpr void clear_hits(HitPacket<W>& hits) {
    for (int i = 0; i < W; ++i) {
        hits.Ng_x[i] = hits.Ng_y[i] = hits.Ng_z[i] = 0.0f;
        hits.u[i] = hits.v[i] = 0.0f;
        hits.prim_id[i] = kInvalidPrim;
        hits.geom_id[i] = kInvalidPrim;
        hits.inst_id[i] = kInvalidPrim;
    }
}

} // namespace kdpack
