// Culling a leaf's triangles by the frustum of a group of rays with one common origin (camera
// tiles), before any per-packet test (Reshetov, "Faster ray packets - triangle intersection
// through vertex culling", IRT 2007, in the corner-ray form of the projection test).
//
// The group's directions, seen along a dominant axis m on which none of them is zero, have the
// slopes D_u / D_m and D_v / D_m in a rectangle; its four corners give four corner directions C_i
// whose convex cone holds every direction of the group (the slopes are an affine image of the
// directions scaled to |D_m| = 1). With the origin O shared, a ray's hit point on a triangle's
// plane is O + (num / den(D)) D with the same num for every ray and den linear in D, so when the
// four den(C_i) have one sign the ray's point is a convex combination of the corners' points P_i.
// Wald's barycentric beta and gamma are affine on the plane, so if all four corners have
// beta < 0 (or gamma < 0, or beta + gamma > 1) every ray of the group misses the triangle.
//
// Rounding. Each corner's value is compared with a margin that bounds both the corner's own
// rounding and that of the projection test of any ray of the group, whose terms (|O|, |hit
// point|) are convex combinations of the corners' (docs/traversal.md, "Frustum culling"). The
// plane's num is computed the same way for every ray, so its rounding moves all rays' points
// onto one shifted plane and keeps them in the corners' hull; den's relative rounding is kept
// small by culling only where den does not cancel (|den| >= half its terms' magnitude, a bound
// that holds for every direction of the cone once it holds at the corners).
#pragma once

#include <cfloat>
#include <cstdint>

#include "kdpack/triangle_accel.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"
#include "simd/triangle_kernels.hpp"

namespace kdpack::simd {

/// The four corner rays of a group with a common origin, lane i holding corner i % 4 (a
/// register packet of any width is a whole number of fours). valid = false when the group has
/// no common origin or no axis on which every direction is non-zero: then nothing is culled.
template <class Arch>
struct GroupFrustum {
    Floats<Arch> org[3];
    Floats<Arch> dir[3];
    bool valid = false;
};

/// Relative rounding margin of the cull: a few ulps for each of the test's roundings (the
/// plane's den, the division, the hit point, the barycentric sums), on each side.
inline constexpr float kFrustumMargin = 64.0f * FLT_EPSILON;

/// The frustum of the active lanes of `count` register packets that share one direction octant
/// (the group traversal's precondition), or an invalid one. Inlined: the traversal functions
/// it is part of make no out-of-line calls (the vectorization guard checks that).
template <class Arch>
[[gnu::always_inline]] inline GroupFrustum<Arch> group_frustum(const RayPacket<Arch>* rays,
                                                               int count) {
    using F = Floats<Arch>;
    constexpr int W = kWidthOf<Arch>;
    GroupFrustum<Arch> frustum;
    // The common origin: the first active lane's, compared bit for bit with every other lane.
    int first = -1;
    for (int g = 0; g < count && first < 0; ++g)
        if (xsimd::any(rays[g].active)) first = g;
    if (first < 0) return frustum;
    alignas(64) float lane_values[W];
    const int lane = std::countr_zero(to_bitmask(rays[first].active));
    float origin[3], direction[3];
    for (int a = 0; a < 3; ++a) {
        rays[first].org[a].store_aligned(lane_values);
        origin[a] = lane_values[lane];
        rays[first].dir[a].store_aligned(lane_values);
        direction[a] = lane_values[lane];
    }
    // The dominant axis of the first lane's direction: the other lanes share its sign.
    int m = 0;
    for (int a = 1; a < 3; ++a)
        if (std::fabs(direction[a]) > std::fabs(direction[m])) m = a;
    const int u = m == 2 ? 0 : m + 1, v = u == 2 ? 0 : u + 1;
    const F inf(kInfinity);
    F lo_u = inf, hi_u = -inf, lo_v = inf, hi_v = -inf;
    for (int g = 0; g < count; ++g) {
        const RayPacket<Arch>& r = rays[g];
        if (xsimd::none(r.active)) continue;
        Mask<Arch> same = (r.org[0] == F(origin[0])) & (r.org[1] == F(origin[1])) &
                          (r.org[2] == F(origin[2])) & (r.dir[m] != F(0.0f));
        if (to_bitmask(and_not(r.active, same)) != 0) return frustum;
        const F su = r.dir[u] / r.dir[m], sv = r.dir[v] / r.dir[m];
        lo_u = xsimd::select(r.active & (su < lo_u), su, lo_u);
        hi_u = xsimd::select(r.active & (su > hi_u), su, hi_u);
        lo_v = xsimd::select(r.active & (sv < lo_v), sv, lo_v);
        hi_v = xsimd::select(r.active & (sv > hi_v), sv, hi_v);
    }
    // Widened by the slopes' rounding (one division each), so that the exact slopes of every
    // direction lie inside; a non-finite slope (an Inf direction) culls nothing.
    const float slope[4] = {reduce_min(lo_u), reduce_max(hi_u), reduce_min(lo_v), reduce_max(hi_v)};
    float widened[4];
    for (int i = 0; i < 4; ++i) {
        if (!(std::fabs(slope[i]) <= FLT_MAX)) return frustum;
        const float pad = 4.0f * FLT_EPSILON * std::fabs(slope[i]) + FLT_MIN;
        widened[i] = i % 2 == 0 ? slope[i] - pad : slope[i] + pad;
    }
    alignas(64) float corner[3][W];
    const float sign = direction[m] < 0.0f ? -1.0f : 1.0f;
    for (int i = 0; i < W; ++i) {
        const int c = i % 4;
        corner[m][i] = sign;
        corner[u][i] = sign * widened[c & 1 ? 1 : 0];
        corner[v][i] = sign * widened[c & 2 ? 3 : 2];
    }
    for (int a = 0; a < 3; ++a) {
        frustum.org[a] = F(origin[a]);
        frustum.dir[a] = F::load_aligned(corner[a]);
    }
    frustum.valid = true;
    return frustum;
}

/// Whether no ray of the frustum's group can hit `tri` with the projection test
/// (test_triangles): see the file comment. False whenever it cannot tell.
template <class Arch>
[[gnu::always_inline]] inline bool frustum_misses(const GroupFrustum<Arch>& frustum,
                                                  const PrecomputedTriangle& tri) {
    using F = Floats<Arch>;
    const ProjectedRays<Arch> c = project<Arch>(frustum.org, frustum.dir, tri.k);
    const F n_u(tri.n_u), n_v(tri.n_v);
    const PlaneDistances<Arch> plane = plane_distance(c, n_u, n_v, F(tri.n_d));
    const F terms = (xsimd::abs(c.dk) + xsimd::abs(n_u * c.du)) + xsimd::abs(n_v * c.dv);
    // One sign of den at every corner, and no cancellation in it.
    const F twice = plane.denom + plane.denom, zero(0.0f);
    if (!xsimd::all((plane.denom > zero) & (twice >= terms)) &&
        !xsimd::all((plane.denom < zero) & (zero - twice >= terms)))
        return false;
    const F t = plane.num / plane.denom;
    const F hu = c.ou + t * c.du, hv = c.ov + t * c.dv;
    const F b_nu(tri.b_nu), b_nv(tri.b_nv), b_d(tri.b_d);
    const F c_nu(tri.c_nu), c_nv(tri.c_nv), c_d(tri.c_d);
    const F beta = (b_nu * hu + b_nv * hv) + b_d;
    const F gamma = (c_nu * hu + c_nv * hv) + c_d;
    const F size_u = xsimd::abs(c.ou) + xsimd::abs(hu), size_v = xsimd::abs(c.ov) + xsimd::abs(hv);
    const F margin(kFrustumMargin);
    const F beta_error =
        margin * ((xsimd::abs(b_nu) * size_u + xsimd::abs(b_nv) * size_v) + xsimd::abs(b_d));
    const F gamma_error =
        margin * ((xsimd::abs(c_nu) * size_u + xsimd::abs(c_nv) * size_v) + xsimd::abs(c_d));
    return xsimd::all(beta + beta_error < zero) || xsimd::all(gamma + gamma_error < zero) ||
           xsimd::all((beta + gamma) - (beta_error + gamma_error) > F(1.0f + kFrustumMargin));
}

} // namespace kdpack::simd
