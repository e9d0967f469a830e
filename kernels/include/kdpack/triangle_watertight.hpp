// Watertight ray-triangle intersection: the scalar reference of kdpack's watertight mode.
//
// Follows S. Woop, C. Benthin and I. Wald, "Watertight Ray/Triangle Intersection", Journal of
// Computer Graphics Techniques 2(1), 2013. The ray is made the +z axis of a sheared frame
// (kz = the direction's dominant axis; kx, ky the next two, swapped when D_kz < 0 to keep the
// winding), the three vertices are transformed into that frame relative to the origin, and
// the 2-D edge functions U, V, W of the transformed vertices decide the hit. A vertex is
// transformed the same way for every triangle that uses it, and the edge function of a shared
// edge is evaluated from the same two transformed vertices in both triangles, so its sign is
// consistent (fl(a - b) = -fl(b - a)): a ray through a closed mesh cannot slip between two
// triangles, unlike the projection test with precomputed terms (triangle_accel.hpp).
// Float rounding is monotonic, so a float edge function has either the exact sign of the
// transformed-vertex edge function or is 0; 0 (and an overflow) is re-evaluated in double,
// where products of floats are exact, as the paper does. Edges are inclusive; both sides hit.
// The hit distance is not the paper's interpolation of the transformed vertices' z (whose
// terms are as large as the triangle and cancel on one much larger than its distance from the
// origin, such as a ground plane): it is the distance to the triangle's plane, precomputed as
// the projection test's (plane_distance, triangle_accel.hpp), so the watertight and the
// default mode agree on t. Numerics: docs/robustness.md, "Watertight mode".
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include "kdpack/aligned_vector.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// A ray in the form the watertight test uses (Woop et al. 2013, section 3): the axis
/// permutation (kx, ky, kz) and the shear (sx, sy, sz) that map the direction to +z.
/// A ray that cannot be traced (NaN/Inf origin or direction, zero direction, NaN or empty
/// window) gets the empty window [+inf, -inf], so every test misses.
struct WatertightRay {
    Point3 origin;
    Vec3 direction; ///< for the distance to the triangle's plane
    float tmin = kInfinity, tmax = -kInfinity;
    std::uint32_t kx = 0, ky = 1, kz = 2;
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
};

/// `ray` prepared for the watertight test. Always inlined: it is the set-up of every
/// watertight kernel and traversal, which the vectorization guard requires to call nothing
/// out of line (Clang 14 would otherwise keep it a call).
[[gnu::always_inline]] inline WatertightRay prepare_watertight(const Ray& ray) {
    WatertightRay w;
    const Vec3 d = ray.direction;
    if (!is_finite(ray.origin) || !is_finite(d) || d == Vec3{} || !(ray.tmin <= ray.tmax)) return w;
    w.origin = ray.origin;
    w.direction = d;
    w.tmin = ray.tmin;
    w.tmax = ray.tmax;
    const int kz = dominant_axis(d);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0f) std::swap(kx, ky); // keeps the sign of the edge functions' winding
    w.kx = static_cast<std::uint32_t>(kx);
    w.ky = static_cast<std::uint32_t>(ky);
    w.kz = static_cast<std::uint32_t>(kz);
    w.sx = d[kx] / d[kz]; // |sx|, |sy| <= 1 because kz is dominant
    w.sy = d[ky] / d[kz];
    w.sz = 1.0f / d[kz]; // overflows only for |D_kz| < 2^-128: then t is infinite, a miss
    return w;
}

/// A triangle by its vertices, the watertight test's input (their transformation depends on
/// the ray, so nothing of it is precomputed), and its plane for the hit distance. Make one
/// with make_watertight_triangle: the default plane (n_d NaN) never hits.
struct WatertightTriangle {
    Point3 a, b, c;
    std::uint32_t prim = kInvalidPrim;
    TrianglePlane plane{0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 0};
};
static_assert(sizeof(WatertightTriangle) == 56);

/// Triangle (a, b, c) with primitive id `prim` and its plane (triangle_plane). A triangle
/// without one (NaN/Inf vertices, a zero normal, coordinates near FLT_MAX) never hits.
inline WatertightTriangle make_watertight_triangle(Point3 a, Point3 b, Point3 c,
                                                   std::uint32_t prim) {
    WatertightTriangle tri{a, b, c, prim};
    if (const std::optional<TrianglePlane> plane = triangle_plane(a, b, c)) tri.plane = *plane;
    return tri;
}

/// One (ray, triangle) pair in the sheared frame: vertex coordinates relative to the origin,
/// x and y sheared, z scaled by sz (so the hit's t is the z of the hit point).
struct ShearedTriangle {
    float ax, ay, az, bx, by, bz, cx, cy, cz;
};

/// What the edge-function stage decided: u (weight of b) and v (weight of c) are meaningful
/// only when `hit`.
struct WatertightCandidate {
    float u = 0.0f, v = 0.0f;
    bool hit = false;
};

namespace detail {

/// Accepts t if it lies in [tmin, tmax], strictly before `closest`, and is finite.
[[gnu::always_inline]] inline bool watertight_window(float t, float tmin, float tmax,
                                                     float closest) {
    return t >= tmin && t <= tmax && t < closest && t <= FLT_MAX && t >= -FLT_MAX;
}

/// The double-precision re-evaluation (Woop et al. 2013, section 4.1), used when a float
/// edge function is 0 or not finite: products of two floats are exact in double, so the
/// edge functions have their exact sign, and their sums do not overflow for float inputs.
[[gnu::always_inline]] inline WatertightCandidate watertight_in_double(const ShearedTriangle& s) {
    const double u = double{s.cx} * s.by - double{s.cy} * s.bx;
    const double v = double{s.ax} * s.cy - double{s.ay} * s.cx;
    const double w = double{s.bx} * s.ay - double{s.by} * s.ax;
    WatertightCandidate c;
    if (!((u >= 0.0 && v >= 0.0 && w >= 0.0) || (u <= 0.0 && v <= 0.0 && w <= 0.0))) return c;
    const double det = (u + v) + w;
    if (det == 0.0) return c; // the ray lies in the triangle's plane, or a zero-area triangle
    c.u = static_cast<float>(v / det);
    c.v = static_cast<float>(w / det);
    c.hit = true;
    return c;
}

} // namespace detail

/// The sheared frame of `tri` for `ray` (Woop et al. 2013, algorithm lines 1-9).
inline ShearedTriangle shear(const WatertightTriangle& tri, const WatertightRay& ray) {
    const float org[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const auto axis = [&](const Point3& p, std::uint32_t k) {
        const float coords[3] = {p.x, p.y, p.z};
        return coords[k] - org[k];
    };
    const auto transform = [&](const Point3& p, float& x, float& y, float& z) {
        const float pz = axis(p, ray.kz);
        x = axis(p, ray.kx) - ray.sx * pz;
        y = axis(p, ray.ky) - ray.sy * pz;
        z = ray.sz * pz;
    };
    ShearedTriangle s;
    transform(tri.a, s.ax, s.ay, s.az);
    transform(tri.b, s.bx, s.by, s.bz);
    transform(tri.c, s.cx, s.cy, s.cz);
    return s;
}

/// The edge-function stage on a sheared triangle, in float with the double fallback. This
/// exact sequence of operations is what the SIMD kernels
/// (kdpack/simd/triangle_watertight_kernels.hpp) reproduce.
inline WatertightCandidate test_sheared(const ShearedTriangle& s) {
    const float u = s.cx * s.by - s.cy * s.bx; // edge b-c: weight of a
    const float v = s.ax * s.cy - s.ay * s.cx; // edge c-a: weight of b
    const float w = s.bx * s.ay - s.by * s.ax; // edge a-b: weight of c
    // 0 may be a rounded non-zero and an overflow has no sign: decide both exactly.
    if (u == 0.0f || v == 0.0f || w == 0.0f || !(std::fabs(u) <= FLT_MAX) ||
        !(std::fabs(v) <= FLT_MAX) || !(std::fabs(w) <= FLT_MAX))
        return detail::watertight_in_double(s);
    WatertightCandidate c;
    // Non-zero and finite here: the signs are exact, so "all one sign" is the inside test.
    if (!((u > 0.0f && v > 0.0f && w > 0.0f) || (u < 0.0f && v < 0.0f && w < 0.0f))) return c;
    const float det = (u + v) + w; // same-sign, non-zero terms: det != 0
    c.u = v / det;
    c.v = w / det;
    c.hit = true;
    return c;
}

/// The distance along `ray` to the plane of `tri` (NaN for a triangle without a plane).
[[gnu::always_inline]] inline float plane_t(const WatertightTriangle& tri,
                                            const WatertightRay& ray) {
    const TrianglePlane& plane = tri.plane;
    const PlaneDistance p = plane_distance(project(ray.origin, ray.direction, plane.k), plane.n_u,
                                           plane.n_v, plane.n_d);
    return p.num / p.denom;
}

/// Watertight intersection: if `ray` hits `tri` within [tmin, tmax] strictly before hit.t,
/// sets hit = {t, u, v, tri.prim} and returns true. u (weight of b) and v (weight of c) lie
/// in [0, 1] and u + v <= 1 up to one rounding; a reported hit is finite. Triangles with
/// NaN/Inf vertices or without a plane, zero-area triangles and rays in the triangle's plane
/// miss.
inline bool intersect(const WatertightTriangle& tri, const WatertightRay& ray, Hit& hit) {
    if (!is_finite(tri.a) || !is_finite(tri.b) || !is_finite(tri.c)) return false;
    const WatertightCandidate c = test_sheared(shear(tri, ray));
    if (!c.hit) return false;
    const float t = plane_t(tri, ray);
    if (!detail::watertight_window(t, ray.tmin, ray.tmax, hit.t)) return false;
    hit = {t, c.u, c.v, tri.prim};
    return true;
}

/// M-wide AoSoA block of triangles for the watertight kernels. The edge functions' frame
/// depends on the ray only, but the lanes share their planes' axis k, so that one ray projects
/// once per block for the plane distance (as TriangleBlock, triangle_accel.hpp). Lane i is a
/// real triangle iff bit i of valid_mask is set; padding lanes have all vertices at the origin
/// (zero area) and no plane (they can never hit) and prim = kInvalidPrim. Blocks hold only
/// triangles with finite vertices (append_watertight_blocks skips the others).
template <int M>
struct alignas(kSimdAlignment) WatertightBlock {
    static_assert(M == 4 || M == 8 || M == 16, "blocks match the SIMD widths 4, 8, 16");
    static constexpr int width = M;
    float vertex[3][3][M]; ///< [corner a, b, c][axis x, y, z][lane]
    float n_u[M], n_v[M], n_d[M];
    std::uint32_t prim[M];
    std::uint32_t k; ///< every lane's plane axis
    std::uint32_t valid_mask;
    // The compiler pads to the next multiple of 64 bytes (see docs/data_layout.md).

    /// Lane i as a WatertightTriangle (padding lanes included).
    WatertightTriangle lane(int i) const {
        const auto corner = [&](int v) {
            return Point3{vertex[v][0][i], vertex[v][1][i], vertex[v][2][i]};
        };
        return {corner(0), corner(1), corner(2), prim[i], {n_u[i], n_v[i], n_d[i], k}};
    }
    /// Number of real lanes.
    int count() const { return __builtin_popcount(valid_mask); }
};
static_assert(sizeof(WatertightBlock<4>) == 256 && alignof(WatertightBlock<4>) == 64);
static_assert(sizeof(WatertightBlock<8>) == 448 && alignof(WatertightBlock<8>) == 64);
static_assert(sizeof(WatertightBlock<16>) == 896 && alignof(WatertightBlock<16>) == 64);

/// A 64-byte aligned array of watertight blocks.
template <int M>
using WatertightBlockVector = AlignedVector<WatertightBlock<M>>;

namespace detail {

template <int M>
void set_watertight_lane(WatertightBlock<M>& block, int lane, const WatertightTriangle& tri) {
    const Point3 corners[3] = {tri.a, tri.b, tri.c};
    for (int v = 0; v < 3; ++v)
        for (int axis = 0; axis < 3; ++axis)
            block.vertex[v][axis][lane] = corners[v][axis];
    block.n_u[lane] = tri.plane.n_u;
    block.n_v[lane] = tri.plane.n_v;
    block.n_d[lane] = tri.plane.n_d;
    block.prim[lane] = tri.prim;
}

} // namespace detail

/// Appends the triangles with finite vertices of `tris` in blocks grouped by their planes'
/// axis k (groups in order k = 0, 1, 2, input order kept within a group), the last block of
/// each group padded. Returns how many blocks were appended.
template <int M>
std::size_t append_watertight_blocks(WatertightBlockVector<M>& out,
                                     std::span<const WatertightTriangle> tris) {
    // A triangle with a non-finite vertex gets no axis of the three groups, so it is skipped
    // (a filter view here would not compile with Clang 14 on libstdc++ 12's ranges).
    const auto axis_or_none = [](const WatertightTriangle& t) {
        const bool finite = is_finite(t.a) && is_finite(t.b) && is_finite(t.c);
        return finite ? t.plane.k : std::uint32_t{3};
    };
    return detail::append_grouped_by_axis(
        out, tris, axis_or_none,
        [](WatertightBlock<M>& block) {
            for (int i = 0; i < M; ++i)
                detail::set_watertight_lane(block, i, WatertightTriangle{});
        },
        detail::set_watertight_lane<M>);
}

} // namespace kdpack
