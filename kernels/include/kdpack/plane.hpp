// Planes in implicit form and the ray-plane intersection.
//
// A plane is the set of points p with dot(N, p) + d = 0 (Hessian form when |N| = 1; the
// normal need not be unit length). The ray-plane parameter is the classic
// t = (P' - O).N / (D.N) for any point P' on the plane; with P' eliminated through d this is
// t = -(N.O + d) / (D.N). The parallel case D.N == 0 is classified, never divided, so no
// infinity or NaN leaks out as a "hit". Tolerances: docs/numerics.md, section "Plane".
#pragma once

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// The plane {p : dot(normal, to_vec(p)) + d == 0}. The normal's length is free (see
/// signed_distance); a zero normal makes the plane degenerate (intersect() reports parallel).
struct Plane {
    Vec3 normal;
    float d;
};

/// The plane through `p` with normal `n` (not normalised): d = -dot(n, p).
inline Plane plane_from_point_normal(Point3 p, Vec3 n) {
    return {n, -dot(n, to_vec(p))};
}

/// The plane a x + b y + c z + d = 0.
inline Plane plane_from_coefficients(float a, float b, float c, float d) {
    return {{a, b, c}, d};
}

/// dot(normal, p) + d: positive on the side the normal points to, zero on the plane. It is
/// in units of |normal|, i.e. the Euclidean distance times |normal|; it is the Euclidean
/// distance only for a unit normal. (With P' on the plane it equals -(P' - p).N.)
inline float signed_distance(const Plane& plane, Point3 p) {
    return dot(plane.normal, to_vec(p)) + plane.d;
}

/// Outcome of a ray-plane test.
enum class PlaneHitKind {
    hit,               ///< one crossing at t, tmin <= t <= tmax, t finite
    parallel_outside,  ///< D.N == 0 and the origin is off the plane (or the normal is zero)
    parallel_in_plane, ///< D.N == 0 and the origin lies exactly on the plane: every t is on it
    out_of_range,      ///< no crossing in [tmin, tmax] (or t not finite, or non-finite input)
};

/// Result of intersect(Plane, Ray); `t` is only meaningful when kind == hit.
struct PlaneHit {
    PlaneHitKind kind;
    float t;
};

/// Ray-plane intersection t = -(N.O + d) / (D.N). "Parallel" means D.N is exactly zero: a
/// nearly parallel ray divides and gets a large t, which is rejected as out_of_range if it
/// overflows to infinity or leaves the window. Non-finite input (NaN or infinite origin,
/// direction, normal or d) is reported as out_of_range.
inline PlaneHit intersect(const Plane& plane, const Ray& ray) {
    // Checked up front: an infinite direction would give t = x / inf = 0, a false hit.
    if (!is_finite(ray.origin) || !is_finite(ray.direction) || !is_finite(plane.normal) ||
        !is_finite(plane.d))
        return {PlaneHitKind::out_of_range, 0.0f};
    const float numerator = -signed_distance(plane, ray.origin); // = (P' - O).N
    const float denominator = dot(ray.direction, plane.normal);
    if (denominator == 0.0f) {
        // Exact test on purpose: "in plane" is a property of the computed distance, and a
        // tolerance here would have to be scaled by the caller's units anyway.
        const bool in_plane = numerator == 0.0f && plane.normal != Vec3{};
        return {in_plane ? PlaneHitKind::parallel_in_plane : PlaneHitKind::parallel_outside, 0.0f};
    }
    const float t = numerator / denominator;
    if (!is_finite(t) || !ray.contains(t)) return {PlaneHitKind::out_of_range, t};
    return {PlaneHitKind::hit, t};
}

} // namespace kdpack
