// Ray-slab and ray-box intersection: the convex-primitive contract of the kernels.
//
// A slab is the region between two parallel planes; a box is three axis-aligned slabs
// (Kay & Kajiya 1986). Along the ray each slab is met at t1 = s1 / (D.N) and t2 = s2 / (D.N),
// ordered so that near = min(t1, t2) <= far = max(t1, t2); the ray is inside the convex
// primitive on the intersection of all [near, far] and of [ray.tmin, ray.tmax].
//
// Exact semantics (the SIMD packet kernels reproduce them bit for bit; docs/numerics.md):
//  * inv = 1 / (D.N) in IEEE arithmetic, so a zero component gives inv = +-inf (by the sign
//    of the zero) and the plane parameters become +-inf: no division by zero is special-cased
//    (Williams et al., "An efficient and robust ray-box intersection algorithm", 2005).
//  * t = (plane offset - O.N) * inv. That is NaN only for 0 * inf: the origin lies exactly on
//    a boundary plane and the ray runs inside that plane. The boundary is inclusive, so such
//    a slab imposes no constraint at all (for a non-empty slab the other plane's parameter is
//    then the non-constraining infinity anyway).
//  * enter = max(tmin, near...), exit = min(tmax, far...) over the constraining slabs. The
//    result is non-empty iff enter <= exit and it contains a finite t (enter < +inf and
//    exit > -inf): a slab that is reached only "at infinity" is a miss, since no finite
//    point of the ray is inside it.
//  * No ulp padding: the interval is the computed one. A traversal that must be conservative
//    pads it itself (e.g. exit *= 1 + 2 * gamma(3) as in pbrt).
//  * Non-finite origin or direction, a NaN window, an empty box and a zero or non-finite slab
//    normal all give an empty Interval.
#pragma once

#include <algorithm>
#include <cmath>

#include "kdpack/box.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

namespace detail {

/// Running [enter, exit] of a ray against a set of slabs.
struct SlabClip {
    float enter, exit;

    /// Narrows the range by the slab met at parameters t1 and t2 (either order). A NaN
    /// parameter means the ray lies in a boundary plane: inclusive boundary, no constraint.
    void clip(float t1, float t2) {
        if (std::isnan(t1) || std::isnan(t2)) return;
        enter = std::max(enter, std::min(t1, t2));
        exit = std::min(exit, std::max(t1, t2));
    }
    /// The final interval; empty unless it holds a finite t. A NaN tmin or tmax stays in
    /// enter/exit (std::max/min keep their first argument on NaN) and so also gives empty.
    Interval result() const {
        if (enter <= exit && enter < kInfinity && exit > -kInfinity) return {enter, exit};
        return {};
    }
};

/// Whether `inv` is 1/x for a finite x: not NaN and not zero (1/+-inf == +-0).
inline bool is_inverse_of_finite(float inv) {
    return !std::isnan(inv) && inv != 0.0f;
}

} // namespace detail

/// Ray against the slab between the planes dot(normal, p) + d_near = 0 and
/// dot(normal, p) + d_far = 0 (the two names are only labels: the parameters are ordered
/// internally, t1 <= t2). Returns the part of [ray.tmin, ray.tmax] inside the slab.
inline Interval intersect_slab(const Ray& ray, Vec3 normal, float d_near, float d_far) {
    if (!is_finite(ray.origin) || !is_finite(ray.direction) || !is_finite(normal) ||
        normal == Vec3{} || !is_finite(d_near) || !is_finite(d_far))
        return {};
    const float origin_offset = dot(normal, to_vec(ray.origin));
    const float inv = 1.0f / dot(normal, ray.direction);
    detail::SlabClip range{ray.tmin, ray.tmax};
    range.clip((-d_near - origin_offset) * inv, (-d_far - origin_offset) * inv);
    return range.result();
}

/// Ray against a box with a caller-precomputed inv_dir = (1/D.x, 1/D.y, 1/D.z) (the hot-path
/// form: a traversal computes it once per ray). Same semantics and bit-identical results as
/// intersect(box, ray); an inv_dir component that is NaN or zero (D not finite) gives empty.
inline Interval intersect(const Box3& box, const Ray& ray, Vec3 inv_dir) {
    if (box.empty() || !is_finite(ray.origin) || !detail::is_inverse_of_finite(inv_dir.x) ||
        !detail::is_inverse_of_finite(inv_dir.y) || !detail::is_inverse_of_finite(inv_dir.z))
        return {};
    detail::SlabClip range{ray.tmin, ray.tmax};
    for (int axis = 0; axis < 3; ++axis) {
        const float o = ray.origin[axis], inv = inv_dir[axis];
        range.clip((box.lo[axis] - o) * inv, (box.hi[axis] - o) * inv);
    }
    return range.result();
}

/// Ray against an axis-aligned box as three axis slabs (see the file comment for the exact
/// boundary and NaN semantics).
inline Interval intersect(const Box3& box, const Ray& ray) {
    const Vec3 d = ray.direction;
    return intersect(box, ray, Vec3{1.0f / d.x, 1.0f / d.y, 1.0f / d.z});
}

} // namespace kdpack
