// SIMD ray-triangle kernels over Wald's precomputed terms, written once over the xsimd arch.
//
// Three shapes (Wald 2004, ch. 7; Mitsuba's and Embree's k-uniform leaf blocks):
//   packet x one triangle   W rays, one triangle: k is a scalar, so projecting the packet is
//                           choosing three of its rows; the terms are broadcast.
//   one ray x block         one ray, a k-uniform block of M triangles (M a multiple of W):
//                           the ray's projected components are broadcast, the terms loaded.
//   packet x block          W rays, each real lane of a block in turn (k projected once).
// Each has a closest-hit and an any-hit form (template parameter AnyHit). All reproduce the
// scalar reference kdpack::intersect(const PrecomputedTriangle&, const Ray&, Hit&) operation
// for operation; with -ffp-contract=off on both sides the results are bit-identical
// (docs/numerics.md, "SIMD vs scalar tolerances").
//
// Closest hit: a lane takes a candidate only if t < its current t, so of several triangles at
// the same t the one tested first (earlier block, lower lane) is kept, exactly as a scalar
// loop in storage order would.
#pragma once

#include <cfloat>
#include <cstdint>

#include "kdpack/triangle_accel.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"

namespace kdpack::simd {

/// The packet seen through projection axis k: rows k, k+1, k+2 (mod 3) of origin and direction.
template <class Arch>
struct ProjectedRays {
    Floats<Arch> ok, ou, ov, dk, du, dv;
};

/// Rows k, k+1, k+2 (mod 3) of a packet's origin and direction rows.
template <class Arch>
[[gnu::always_inline]] inline ProjectedRays<Arch>
project(const Floats<Arch> (&org)[3], const Floats<Arch> (&dir)[3], std::uint32_t k) {
    const std::uint32_t ku = next_axis(k), kv = next_axis(ku);
    return {org[k], org[ku], org[kv], dir[k], dir[ku], dir[kv]};
}

template <class Arch>
[[gnu::always_inline]] inline ProjectedRays<Arch> project(const RayPacket<Arch>& rays,
                                                          std::uint32_t k) {
    return project<Arch>(rays.org, rays.dir, k);
}

/// One ray broadcast to every lane, seen through projection axis k.
template <class Arch>
[[gnu::always_inline]] inline ProjectedRays<Arch> project(Point3 origin, Vec3 direction,
                                                          std::uint32_t k) {
    using F = Floats<Arch>;
    const ProjectedRay r = kdpack::project(origin, direction, k);
    return {F(r.ok), F(r.ou), F(r.ov), F(r.dk), F(r.du), F(r.dv)};
}

template <class Arch>
[[gnu::always_inline]] inline ProjectedRays<Arch> project(const Ray& ray, std::uint32_t k) {
    return project<Arch>(ray.origin, ray.direction, k);
}

/// kdpack::plane_distance per lane: t = num / denom.
template <class Arch>
struct PlaneDistances {
    Floats<Arch> num, denom;
};

template <class Arch>
[[gnu::always_inline]] inline PlaneDistances<Arch>
plane_distance(const ProjectedRays<Arch>& r, const Floats<Arch>& n_u, const Floats<Arch>& n_v,
               const Floats<Arch>& n_d) {
    return {((n_d - r.ok) - n_u * r.ou) - n_v * r.ov, (r.dk + n_u * r.du) + n_v * r.dv};
}

/// The nine precomputed terms as batches (one triangle per lane, or one broadcast).
template <class Arch>
struct TriangleTerms {
    Floats<Arch> n_u, n_v, n_d, b_nu, b_nv, b_d, c_nu, c_nv, c_d;

    [[gnu::always_inline]] static TriangleTerms broadcast(const PrecomputedTriangle& t) {
        return {Floats<Arch>(t.n_u),  Floats<Arch>(t.n_v),  Floats<Arch>(t.n_d),
                Floats<Arch>(t.b_nu), Floats<Arch>(t.b_nv), Floats<Arch>(t.b_d),
                Floats<Arch>(t.c_nu), Floats<Arch>(t.c_nv), Floats<Arch>(t.c_d)};
    }
    /// Lane i of a block, broadcast.
    template <int M>
    [[gnu::always_inline]] static TriangleTerms broadcast(const TriangleBlock<M>& b, int i) {
        return {Floats<Arch>(b.n_u[i]),  Floats<Arch>(b.n_v[i]),  Floats<Arch>(b.n_d[i]),
                Floats<Arch>(b.b_nu[i]), Floats<Arch>(b.b_nv[i]), Floats<Arch>(b.b_d[i]),
                Floats<Arch>(b.c_nu[i]), Floats<Arch>(b.c_nv[i]), Floats<Arch>(b.c_d[i])};
    }
    /// Lanes [first, first + W) of a block (aligned: the block's rows are 4 M bytes apart).
    template <int M>
    [[gnu::always_inline]] static TriangleTerms load(const TriangleBlock<M>& b, int first) {
        auto row = [first](const float* r) { return Floats<Arch>::load_aligned(r + first); };
        return {row(b.n_u), row(b.n_v),  row(b.n_d),  row(b.b_nu), row(b.b_nv),
                row(b.b_d), row(b.c_nu), row(b.c_nv), row(b.c_d)};
    }
};

/// Per-lane outcome of the test; t, u, v are meaningful only in the lanes of `hit`.
template <class Arch>
struct TriangleCandidates {
    Floats<Arch> t, u, v;
    Mask<Arch> hit;
};

/// The core test of the scalar reference on W (ray, triangle) pairs: the lanes of `lanes`
/// whose hit lies in [tmin, tmax], before `closest` and inside the triangle (edges
/// inclusive). Returns early, with hit all false, once no lane survives the distance test.
template <class Arch>
[[gnu::always_inline]] inline TriangleCandidates<Arch>
test_triangles(const ProjectedRays<Arch>& r, const TriangleTerms<Arch>& tri,
               const Floats<Arch>& tmin, const Floats<Arch>& tmax, const Floats<Arch>& closest,
               Mask<Arch> lanes) {
    using F = Floats<Arch>;
    // Same operations, same order as the scalar reference (no fused multiply-add).
    const PlaneDistances<Arch> plane = plane_distance(r, tri.n_u, tri.n_v, tri.n_d);
    TriangleCandidates<Arch> c;
    c.t = plane.num / plane.denom;
    c.u = c.v = F(0.0f);
    narrow(lanes, (c.t >= tmin) & (c.t <= tmax) & (c.t < closest) &
                      (xsimd::abs(plane.denom) <= F(FLT_MAX)));
    c.hit = lanes;
    if (xsimd::none(lanes)) return c;
    const F hu = r.ou + c.t * r.du;
    const F hv = r.ov + c.t * r.dv;
    c.u = (tri.b_nu * hu + tri.b_nv * hv) + tri.b_d;
    c.v = (tri.c_nu * hu + tri.c_nv * hv) + tri.c_d;
    narrow(lanes, (c.u >= F(0.0f)) & (c.v >= F(0.0f)) & (c.u + c.v <= F(1.0f)));
    c.hit = lanes;
    return c;
}

/// Packet x one triangle. Closest hit: updates `hits` in the lanes where the triangle is
/// closer, with prim = `id`, and returns them. AnyHit: returns the lanes the triangle occludes
/// (hits.t still bounds the distance; pass HitPacket::none() for a plain occlusion query),
/// hits untouched.
template <bool AnyHit, class Arch>
[[gnu::always_inline]] inline Mask<Arch>
intersect_triangle(const RayPacket<Arch>& rays, const Mask<Arch>& lanes,
                   const PrecomputedTriangle& tri, HitPacket<Arch>& hits, std::uint32_t id) {
    const TriangleCandidates<Arch> c =
        test_triangles(project(rays, tri.k), TriangleTerms<Arch>::broadcast(tri), rays.tmin,
                       rays.tmax, hits.t, lanes);
    if constexpr (!AnyHit) {
        if (xsimd::any(c.hit))
            hits.update(c.hit, c.t, c.u, c.v, Ints<Arch>(static_cast<std::int32_t>(id)));
    }
    return c.hit;
}

/// intersect_triangle with the triangle's own primitive id.
template <bool AnyHit, class Arch>
[[gnu::always_inline]] inline Mask<Arch>
intersect_triangle(const RayPacket<Arch>& rays, const Mask<Arch>& lanes,
                   const PrecomputedTriangle& tri, HitPacket<Arch>& hits) {
    return intersect_triangle<AnyHit>(rays, lanes, tri, hits, tri.prim);
}

/// Packet x block: the block's real lanes in order. Closest hit: returns the lanes whose hit
/// was updated. AnyHit: returns the occluded lanes, dropping each from further tests and
/// returning as soon as every lane of `lanes` is occluded.
template <bool AnyHit, class Arch, int M>
[[gnu::always_inline]] inline Mask<Arch>
intersect_block(const RayPacket<Arch>& rays, Mask<Arch> lanes, const TriangleBlock<M>& block,
                HitPacket<Arch>& hits) {
    const ProjectedRays<Arch> projected = project(rays, block.k);
    Mask<Arch> found = no_lanes<Arch>();
    for (std::uint32_t bits = block.valid_mask; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const TriangleCandidates<Arch> c =
            test_triangles(projected, TriangleTerms<Arch>::broadcast(block, i), rays.tmin,
                           rays.tmax, hits.t, lanes);
        if (xsimd::none(c.hit)) continue;
        found = found | c.hit;
        if constexpr (AnyHit) {
            lanes = and_not(lanes, c.hit);
            if (xsimd::none(lanes)) break;
        } else {
            hits.update(c.hit, c.t, c.u, c.v, Ints<Arch>(static_cast<std::int32_t>(block.prim[i])));
        }
    }
    return found;
}

/// The nearest of the candidate lanes `bits` of one ray's test against W triangles (the lowest
/// lane on ties, as a scalar loop in storage order), as a Hit with the lane's primitive id
/// from `prims` (the block's ids of those W lanes).
template <class Arch>
[[gnu::always_inline]] inline Hit nearest_candidate(const TriangleCandidates<Arch>& c,
                                                    std::uint32_t bits,
                                                    const std::uint32_t* prims) {
    constexpr int W = kWidthOf<Arch>;
    alignas(64) float t[W], u[W], v[W];
    c.t.store_aligned(t);
    c.u.store_aligned(u);
    c.v.store_aligned(v);
    int best = __builtin_ctz(bits);
    for (bits &= bits - 1; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        if (t[i] < t[best]) best = i;
    }
    return {t[best], u[best], v[best], prims[best]};
}

/// One ray x block, W triangles at a time. Closest hit: if a real lane is hit in
/// [ray.tmin, ray.tmax] strictly before hit.t, sets `hit` to the nearest (lowest lane on ties)
/// and returns true. AnyHit: returns whether any real lane is hit (hit.t still bounds it).
template <bool AnyHit, class Arch, int M>
[[gnu::always_inline]] inline bool intersect_block(const Ray& ray, const TriangleBlock<M>& block,
                                                   Hit& hit) {
    constexpr int W = kWidthOf<Arch>;
    static_assert(M % W == 0, "a block holds whole batches");
    using F = Floats<Arch>;
    const ProjectedRays<Arch> projected = project<Arch>(ray, block.k);
    const F tmin(ray.tmin), tmax(ray.tmax);
    bool found = false;
    for (int first = 0; first < M; first += W) {
        const std::uint32_t real = (block.valid_mask >> first) & first_lanes(W);
        if (real == 0) continue;
        const TriangleCandidates<Arch> c =
            test_triangles(projected, TriangleTerms<Arch>::load(block, first), tmin, tmax, F(hit.t),
                           from_bitmask<Arch>(real));
        const std::uint32_t bits = to_bitmask(c.hit);
        if (bits == 0) continue;
        if constexpr (AnyHit) return true;
        hit = nearest_candidate(c, bits, block.prim + first);
        found = true;
    }
    return found;
}

} // namespace kdpack::simd
