// SIMD watertight ray-triangle kernels (Woop, Benthin & Wald 2013), written once over the
// xsimd arch; the scalar reference is kdpack/triangle_watertight.hpp.
//
// Three shapes, as for the projection kernels (triangle_kernels.hpp):
//   packet x one triangle   W rays, one triangle: the permutation (kx, ky, kz) differs per
//                           lane, so each transformed coordinate is picked from the three
//                           rows with two selects;
//   one ray x block         one ray, M triangles of a WatertightBlock: the permutation is a
//                           scalar, so it picks the block's rows directly;
//   packet x block          W rays, each real lane of a block in turn.
// Each has a closest-hit and an any-hit form (template parameter AnyHit). They repeat the
// scalar reference operation for operation (with -ffp-contract=off on both sides), and lanes
// whose float edge function is 0 or overflows are re-evaluated with the reference's own
// double-precision function, so results are bit-identical to the scalar reference. The hit
// distance is the projection kernels' plane distance (triangle_kernels.hpp), on the ray
// projected through the triangle's (or the k-uniform block's) plane axis.
#pragma once

#include <cfloat>
#include <cstdint>

#include "kdpack/triangle_watertight.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"
#include "simd/triangle_kernels.hpp"

namespace kdpack::simd {

/// W rays prepared for the watertight test: kdpack::prepare_watertight per lane, with the
/// permutation stored as one lane mask per (role, axis) pair.
template <class Arch>
struct WatertightPacket {
    Floats<Arch> org[3], dir[3];
    Floats<Arch> sx, sy, sz;
    Floats<Arch> tmin, tmax;        ///< [+inf, -inf] in lanes that cannot be traced
    Mask<Arch> kx[3], ky[3], kz[3]; ///< kx[a]: lane's kx == a
};

namespace detail {

/// The row of `rows` that `is` selects in each lane (exactly one of is[0..2] is true).
template <class Arch>
[[gnu::always_inline]] inline Floats<Arch> pick(const Mask<Arch> (&is)[3],
                                                const Floats<Arch> (&rows)[3]) {
    return xsimd::select(is[0], rows[0], xsimd::select(is[1], rows[1], rows[2]));
}

template <class Arch>
[[gnu::always_inline]] inline Mask<Arch> blend(const Mask<Arch>& m, const Mask<Arch>& a,
                                               const Mask<Arch>& b) {
    return (m & a) | and_not(b, m);
}

template <class Arch>
[[gnu::always_inline]] inline Mask<Arch> finite(const Floats<Arch>& x) {
    return xsimd::abs(x) <= Floats<Arch>(FLT_MAX);
}

} // namespace detail

/// kdpack::prepare_watertight on every lane of `rays` (inactive lanes included; the kernels
/// take the lane mask separately).
template <class Arch>
[[gnu::always_inline]] inline WatertightPacket<Arch>
prepare_watertight(const RayPacket<Arch>& rays) {
    using F = Floats<Arch>;
    using detail::finite;
    const F mx = xsimd::abs(rays.dir[0]), my = xsimd::abs(rays.dir[1]),
            mz = xsimd::abs(rays.dir[2]);
    // kdpack::dominant_axis: x unless y or z is larger, then y unless z is larger.
    const Mask<Arch> z0 = (mx >= my) & (mx >= mz);
    const Mask<Arch> z1 = and_not(my >= mz, z0);
    const Mask<Arch> z2 = ~(z0 | z1);
    WatertightPacket<Arch> w;
    w.kz[0] = z0;
    w.kz[1] = z1;
    w.kz[2] = z2;
    const F dkz = detail::pick(w.kz, rays.dir);
    // kx = kz + 1 and ky = kz + 2 (mod 3), swapped where D_kz < 0.
    const Mask<Arch> swap = dkz < F(0.0f);
    const Mask<Arch> x_is[3] = {z2, z0, z1}, y_is[3] = {z1, z2, z0};
    for (int a = 0; a < 3; ++a) {
        w.kx[a] = detail::blend(swap, y_is[a], x_is[a]);
        w.ky[a] = detail::blend(swap, x_is[a], y_is[a]);
        w.org[a] = rays.org[a];
        w.dir[a] = rays.dir[a];
    }
    w.sx = detail::pick(w.kx, rays.dir) / dkz;
    w.sy = detail::pick(w.ky, rays.dir) / dkz;
    w.sz = F(1.0f) / dkz;
    const Mask<Arch> traceable = finite(rays.org[0]) & finite(rays.org[1]) & finite(rays.org[2]) &
                                 finite(rays.dir[0]) & finite(rays.dir[1]) & finite(rays.dir[2]) &
                                 ((mx != F(0.0f)) | (my != F(0.0f)) | (mz != F(0.0f))) &
                                 (rays.tmin <= rays.tmax);
    w.tmin = xsimd::select(traceable, rays.tmin, F(kInfinity));
    w.tmax = xsimd::select(traceable, rays.tmax, F(-kInfinity));
    return w;
}

/// W (ray, triangle) pairs in the sheared frame (kdpack::ShearedTriangle per lane).
template <class Arch>
struct ShearedTriangles {
    Floats<Arch> ax, ay, az, bx, by, bz, cx, cy, cz;
};

/// kdpack::shear of one triangle for every ray of the packet.
template <class Arch>
[[gnu::always_inline]] inline ShearedTriangles<Arch> shear(const WatertightPacket<Arch>& r,
                                                           const WatertightTriangle& tri) {
    using F = Floats<Arch>;
    const auto transform = [&](const Point3& p, F& x, F& y, F& z) {
        const F rel[3] = {F(p.x) - r.org[0], F(p.y) - r.org[1], F(p.z) - r.org[2]};
        const F pz = detail::pick(r.kz, rel);
        x = detail::pick(r.kx, rel) - r.sx * pz;
        y = detail::pick(r.ky, rel) - r.sy * pz;
        z = r.sz * pz;
    };
    ShearedTriangles<Arch> s;
    transform(tri.a, s.ax, s.ay, s.az);
    transform(tri.b, s.bx, s.by, s.bz);
    transform(tri.c, s.cx, s.cy, s.cz);
    return s;
}

/// kdpack::shear of lanes [first, first + W) of a block for one ray.
template <class Arch, int M>
[[gnu::always_inline]] inline ShearedTriangles<Arch>
shear(const WatertightRay& ray, const WatertightBlock<M>& block, int first) {
    using F = Floats<Arch>;
    const float org[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const F sx(ray.sx), sy(ray.sy), sz(ray.sz);
    const auto transform = [&](int v, F& x, F& y, F& z) {
        const auto rel = [&](std::uint32_t axis) {
            return F::load_aligned(block.vertex[v][axis] + first) - F(org[axis]);
        };
        const F pz = rel(ray.kz);
        x = rel(ray.kx) - sx * pz;
        y = rel(ray.ky) - sy * pz;
        z = sz * pz;
    };
    ShearedTriangles<Arch> s;
    transform(0, s.ax, s.ay, s.az);
    transform(1, s.bx, s.by, s.bz);
    transform(2, s.cx, s.cy, s.cz);
    return s;
}

namespace detail {

/// Lanes `exact` of the edge stage `c` re-evaluated with the reference's double-precision
/// function, one by one (rare: rays through edges and vertices).
template <class Arch>
[[gnu::always_inline]] inline void
redo_in_double(const ShearedTriangles<Arch>& s, std::uint32_t exact, TriangleCandidates<Arch>& c) {
    using F = Floats<Arch>;
    constexpr int W = kWidthOf<Arch>;
    alignas(64) float rows[9][W];
    const F* in[9] = {&s.ax, &s.ay, &s.az, &s.bx, &s.by, &s.bz, &s.cx, &s.cy, &s.cz};
    for (int i = 0; i < 9; ++i)
        in[i]->store_aligned(rows[i]);
    alignas(64) float bu[W], bv[W];
    c.u.store_aligned(bu);
    c.v.store_aligned(bv);
    std::uint32_t hit_bits = to_bitmask(c.hit);
    for (std::uint32_t bits = exact; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const ShearedTriangle lane{rows[0][i], rows[1][i], rows[2][i], rows[3][i], rows[4][i],
                                   rows[5][i], rows[6][i], rows[7][i], rows[8][i]};
        const WatertightCandidate d = kdpack::detail::watertight_in_double(lane);
        if (!d.hit) continue;
        bu[i] = d.u;
        bv[i] = d.v;
        hit_bits |= 1u << i;
    }
    c.u = F::load_aligned(bu);
    c.v = F::load_aligned(bv);
    c.hit = from_bitmask<Arch>(hit_bits);
}

} // namespace detail

/// kdpack::test_sheared on W pairs: the lanes of `lanes` inside the triangle, with their u
/// and v (t is left 0). Lanes whose float edge functions are 0 or overflow go through the
/// reference's double-precision path.
template <class Arch>
[[gnu::always_inline]] inline TriangleCandidates<Arch> test_sheared(const ShearedTriangles<Arch>& s,
                                                                    const Mask<Arch>& lanes) {
    using F = Floats<Arch>;
    using detail::finite;
    const F zero(0.0f);
    const F u = s.cx * s.by - s.cy * s.bx;
    const F v = s.ax * s.cy - s.ay * s.cx;
    const F w = s.bx * s.ay - s.by * s.ax;
    const Mask<Arch> exact =
        and_not(lanes, (u != zero) & (v != zero) & (w != zero) & finite(u) & finite(v) & finite(w));
    const Mask<Arch> inside =
        ((u > zero) & (v > zero) & (w > zero)) | ((u < zero) & (v < zero) & (w < zero));
    TriangleCandidates<Arch> c;
    c.hit = and_not(lanes & inside, exact);
    c.t = c.u = c.v = zero;
    if (xsimd::none(c.hit | exact)) return c;
    const F det = (u + v) + w;
    c.u = v / det;
    c.v = w / det;
    if (xsimd::any(exact)) detail::redo_in_double(s, to_bitmask(exact), c);
    return c;
}

/// The planes of W triangles (one per lane, or one broadcast), as WatertightTriangle holds
/// them.
template <class Arch>
struct WatertightPlanes {
    Floats<Arch> n_u, n_v, n_d;

    [[gnu::always_inline]] static WatertightPlanes broadcast(const TrianglePlane& p) {
        return {Floats<Arch>(p.n_u), Floats<Arch>(p.n_v), Floats<Arch>(p.n_d)};
    }
    /// Lanes [first, first + W) of a block (aligned: the block's rows are 4 M bytes apart).
    template <int M>
    [[gnu::always_inline]] static WatertightPlanes load(const WatertightBlock<M>& b, int first) {
        auto row = [first](const float* r) { return Floats<Arch>::load_aligned(r + first); };
        return {row(b.n_u), row(b.n_v), row(b.n_d)};
    }
};

/// The whole test on W pairs: the edge stage, then, in the lanes inside, t from the plane
/// (`r`: the rays through the planes' axis), kept if it lies in [tmin, tmax], before
/// `closest` and is finite (kdpack::intersect on a WatertightTriangle).
template <class Arch>
[[gnu::always_inline]] inline TriangleCandidates<Arch>
test_watertight(const ShearedTriangles<Arch>& s, const ProjectedRays<Arch>& r,
                const WatertightPlanes<Arch>& planes, const Floats<Arch>& tmin,
                const Floats<Arch>& tmax, const Floats<Arch>& closest, const Mask<Arch>& lanes) {
    TriangleCandidates<Arch> c = test_sheared(s, lanes);
    if (xsimd::none(c.hit)) return c;
    const PlaneDistances<Arch> p = plane_distance(r, planes.n_u, planes.n_v, planes.n_d);
    c.t = p.num / p.denom;
    narrow(c.hit, (c.t >= tmin) & (c.t <= tmax) & (c.t < closest) & detail::finite(c.t));
    return c;
}

/// Packet x one triangle. Closest hit: updates `hits` in the lanes where the triangle is
/// closer, with prim = `id`, and returns them. AnyHit: returns the lanes it occludes (hits.t
/// still bounds the distance), hits untouched. A triangle with a NaN/Inf vertex is a miss.
template <bool AnyHit, class Arch>
[[gnu::always_inline]] inline Mask<Arch>
intersect_watertight_triangle(const WatertightPacket<Arch>& rays, const Mask<Arch>& lanes,
                              const WatertightTriangle& tri, HitPacket<Arch>& hits,
                              std::uint32_t id) {
    if (!is_finite(tri.a) || !is_finite(tri.b) || !is_finite(tri.c)) return no_lanes<Arch>();
    const TriangleCandidates<Arch> c = test_watertight(
        shear(rays, tri), project<Arch>(rays.org, rays.dir, tri.plane.k),
        WatertightPlanes<Arch>::broadcast(tri.plane), rays.tmin, rays.tmax, hits.t, lanes);
    if constexpr (!AnyHit) {
        if (xsimd::any(c.hit))
            hits.update(c.hit, c.t, c.u, c.v, Ints<Arch>(static_cast<std::int32_t>(id)));
    }
    return c.hit;
}

/// intersect_watertight_triangle with the triangle's own primitive id.
template <bool AnyHit, class Arch>
[[gnu::always_inline]] inline Mask<Arch>
intersect_watertight_triangle(const WatertightPacket<Arch>& rays, const Mask<Arch>& lanes,
                              const WatertightTriangle& tri, HitPacket<Arch>& hits) {
    return intersect_watertight_triangle<AnyHit>(rays, lanes, tri, hits, tri.prim);
}

/// Packet x block: the block's real lanes in order. Closest hit: returns the lanes whose hit
/// was updated. AnyHit: returns the occluded lanes, dropping each from further tests.
template <bool AnyHit, class Arch, int M>
[[gnu::always_inline]] inline Mask<Arch>
intersect_watertight_block(const WatertightPacket<Arch>& rays, Mask<Arch> lanes,
                           const WatertightBlock<M>& block, HitPacket<Arch>& hits) {
    const ProjectedRays<Arch> projected = project<Arch>(rays.org, rays.dir, block.k);
    Mask<Arch> found = no_lanes<Arch>();
    for (std::uint32_t bits = block.valid_mask; bits != 0; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const WatertightTriangle tri = block.lane(i);
        const TriangleCandidates<Arch> c = test_watertight(
            shear(rays, tri), projected, WatertightPlanes<Arch>::broadcast(tri.plane), rays.tmin,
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

/// One ray x block, W triangles at a time. Closest hit: if a real lane is hit in
/// [tmin, tmax] strictly before hit.t, sets `hit` to the nearest (lowest lane on ties) and
/// returns true. AnyHit: returns whether any real lane is hit.
template <bool AnyHit, class Arch, int M>
[[gnu::always_inline]] inline bool
intersect_watertight_block(const WatertightRay& ray, const WatertightBlock<M>& block, Hit& hit) {
    constexpr int W = kWidthOf<Arch>;
    static_assert(M % W == 0, "a block holds whole batches");
    using F = Floats<Arch>;
    const ProjectedRays<Arch> projected = project<Arch>(ray.origin, ray.direction, block.k);
    const F tmin(ray.tmin), tmax(ray.tmax);
    bool found = false;
    for (int first = 0; first < M; first += W) {
        const std::uint32_t real = (block.valid_mask >> first) & first_lanes(W);
        if (real == 0) continue;
        const TriangleCandidates<Arch> c = test_watertight(
            shear<Arch>(ray, block, first), projected, WatertightPlanes<Arch>::load(block, first),
            tmin, tmax, F(hit.t), from_bitmask<Arch>(real));
        const std::uint32_t bits = to_bitmask(c.hit);
        if (bits == 0) continue;
        if constexpr (AnyHit) return true;
        hit = nearest_candidate(c, bits, block.prim + first);
        found = true;
    }
    return found;
}

} // namespace kdpack::simd
