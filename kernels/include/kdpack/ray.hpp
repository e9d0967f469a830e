// The parametric ray model L(t) = O + t D and the hit record.
//
// One type covers the three classic ranges; only [tmin, tmax] differs:
//   segment  0 <= t <= 1 with D = P2 - P1   (Ray::segment)
//   ray      0 <= t <  inf                  (Ray::half_line, also the default)
//   line  -inf <  t <  inf                  (Ray::line)
// Kernels accept a hit at t only when tmin <= t <= tmax. The direction is not normalised, so
// t measures multiples of |D|, which is what makes the segment form work.
#pragma once

#include <cstdint>
#include <limits>

#include "kdpack/vec.hpp"

namespace kdpack {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
/// Primitive id of "no primitive" (a miss, or a padding lane).
inline constexpr std::uint32_t kInvalidPrim = 0xffffffffu;

/// A ray with a parametric validity window [tmin, tmax].
struct Ray {
    Point3 origin{0.0f, 0.0f, 0.0f};
    Vec3 direction{0.0f, 1.0f, 0.0f};
    float tmin = 0.0f;
    float tmax = kInfinity;
    /// Embree's ray mask: in a Scene where some geometry has a mask other than all ones, the
    /// ray skips every geometry with (mask & geometry mask) == 0 (docs/api.md, "Geometries").
    std::uint32_t mask = 0xffffffffu;

    /// The point at parameter t.
    constexpr Point3 at(float t) const { return origin + t * direction; }
    /// Whether parameter t lies inside the window (false for NaN).
    constexpr bool contains(float t) const { return t >= tmin && t <= tmax; }

    /// The segment from p1 (t = 0) to p2 (t = 1).
    static constexpr Ray segment(Point3 p1, Point3 p2) { return {p1, p2 - p1, 0.0f, 1.0f}; }
    /// The half line from `origin` along `direction`, 0 <= t < inf.
    static constexpr Ray half_line(Point3 origin, Vec3 direction) {
        return {origin, direction, 0.0f, kInfinity};
    }
    /// The infinite line through `origin` along `direction`.
    static constexpr Ray line(Point3 origin, Vec3 direction) {
        return {origin, direction, -kInfinity, kInfinity};
    }
};

/// Closest-hit record: parameter t, barycentric coordinates u (beta) and v (gamma) of the hit
/// point relative to the triangle's first vertex, the primitive id and, from a Scene, the
/// geometry id and Embree's unnormalised geometric normal Ng = (v1 - v0) x (v2 - v0) of the
/// triangle as given (docs/api.md, "Geometries"). The triangle kernels fill t, u, v, prim.
struct Hit {
    float t = kInfinity;
    float u = 0.0f;
    float v = 0.0f;
    std::uint32_t prim = kInvalidPrim; ///< the triangle's index in its geometry's mesh
    std::uint32_t geom = kInvalidPrim; ///< the geometry's index in the Scene (0 for one mesh)
    Vec3 Ng{};                         ///< geometric normal, not normalised

    constexpr bool valid() const { return prim != kInvalidPrim; }
};

/// Entry/exit range of a ray against a convex primitive (slab, box, sphere, quadric, convex
/// polygon). Empty when !(enter <= exit), which includes NaN bounds.
struct Interval {
    float enter = kInfinity;
    float exit = -kInfinity;

    constexpr bool empty() const { return !(enter <= exit); }
};

} // namespace kdpack
