// Axis-aligned bounding boxes. Ray-box intersection lives in slab.hpp (a box is three slabs).
#pragma once

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// An axis-aligned box [lo, hi]. The default box is empty (lo = +inf, hi = -inf), so that
/// extending it by a point gives that point's box.
struct Box3 {
    Point3 lo{kInfinity, kInfinity, kInfinity};
    Point3 hi{-kInfinity, -kInfinity, -kInfinity};

    constexpr bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    constexpr Vec3 diagonal() const { return hi - lo; }
    constexpr Point3 center() const { return lerp(lo, hi, 0.5f); }
    /// Total surface area; 0 for an empty box. In double: the extents of a finite box reach
    /// 2 FLT_MAX and their products would overflow float from about 1e19 on.
    constexpr double surface_area() const {
        if (empty()) return 0.0;
        const double dx = double{hi.x} - lo.x, dy = double{hi.y} - lo.y, dz = double{hi.z} - lo.z;
        return 2.0 * (dx * dy + dy * dz + dz * dx);
    }
    constexpr void extend(Point3 p) {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    /// This box grown by `pad` on every side (an empty box stays empty).
    constexpr Box3 grown(float pad) const {
        if (empty()) return *this;
        return {lo - Vec3{pad, pad, pad}, hi + Vec3{pad, pad, pad}};
    }
    constexpr void extend(const Box3& b) {
        lo = min(lo, b.lo);
        hi = max(hi, b.hi);
    }
    /// Whether p lies inside or on the boundary.
    constexpr bool contains(Point3 p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
    friend constexpr bool operator==(const Box3&, const Box3&) = default;
};

/// Intersection of two boxes (empty when they do not overlap).
constexpr Box3 intersection(const Box3& a, const Box3& b) {
    return {max(a.lo, b.lo), min(a.hi, b.hi)};
}

} // namespace kdpack
