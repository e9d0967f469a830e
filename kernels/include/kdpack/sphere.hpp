// Ray-sphere intersection, single precision: the scalar reference of the packet sphere kernel.
//
// Follows Haines, Guenther and Akenine-Moeller, "Precision Improvements for Ray/Sphere
// Intersection" (Ray Tracing Gems, 2019, ch. 7):
//   - the discriminant is computed as r^2 - |f - (f.d / d.d) d|^2 (f = O - C), i.e. from the
//     squared distance between the centre and the line, instead of b^2 - 4ac, whose two terms
//     are both ~|f|^2 |d|^2 and cancel for distant small spheres;
//   - the roots come from q = -(b + sign(b) sqrt(disc)) / 2, t0 = q / a, t1 = c / q, so the
//     root nearer the origin is never the difference of two nearly equal numbers.
// The operations below are in the order the packet kernel reproduces; see docs/numerics.md.
#pragma once

#include <cfloat>
#include <cmath>
#include <utility>

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// A sphere of `radius` around `center`. Only radius > 0 (finite) describes a sphere; other
/// radii make every intersection a miss.
struct Sphere {
    Point3 center;
    float radius;
};

/// Convex contract: the root interval [t0, t1] of |O + tD - C| = r intersected with
/// [ray.tmin, ray.tmax]; empty() when no real root or no overlap. Origin inside => enter = tmin.
/// A tangent ray gives the one-point interval [t, t]. Defined misses (empty) for: a zero or
/// denormal direction (|D|^2 < FLT_MIN), any NaN/Inf in the ray origin, direction, centre or
/// radius, a radius <= 0, a NaN tmin/tmax, and roots that overflow to infinity.
inline Interval intersect(const Sphere& sphere, const Ray& ray) {
    const Vec3 d = ray.direction;
    if (!is_finite(ray.origin) || !is_finite(d) || !is_finite(sphere.center) ||
        !is_finite(sphere.radius) || !(sphere.radius > 0.0f))
        return {};
    const float a = dot(d, d);
    if (!(a >= FLT_MIN)) return {}; // zero/denormal direction; also guards the divisions by a

    const Vec3 f = ray.origin - sphere.center;
    const float half_b = dot(f, d); // b / 2 of a t^2 + b t + c
    const float r2 = sphere.radius * sphere.radius;
    // f - (f.d / d.d) d is the centre-to-line offset, perpendicular to d: its length is small
    // when the ray passes near the centre, even if |f| is huge, so no cancellation here.
    const Vec3 offset = f - (half_b / a) * d;
    const float disc = a * (r2 - dot(offset, offset)); // = (b/2)^2 - a c
    if (!(disc >= 0.0f)) return {};                    // no real root (or NaN from overflow)

    // q has the sign of -b, so -(b/2) and the square root add without cancellation.
    const float q = -(half_b + std::copysign(std::sqrt(disc), half_b));
    const float c = dot(f, f) - r2;
    float t0 = q / a;
    // q == 0 only when b == 0 and disc == 0: a double root at t = 0 (c / q would be 0/0).
    float t1 = q != 0.0f ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    if (!is_finite(t0) || !is_finite(t1)) return {};

    // Written as selects, not std::max/min, so a NaN tmin/tmax propagates into the bound and
    // makes the interval empty instead of being silently ignored.
    const float enter = t0 > ray.tmin ? t0 : ray.tmin;
    const float exit = t1 < ray.tmax ? t1 : ray.tmax;
    if (!(enter <= exit)) return {};
    return {enter, exit};
}

/// Unit outward normal at `p`, normalize(p - center). Meant for points on the surface (e.g.
/// ray.at(interval.enter)); undefined (NaN) only at p == center.
inline Vec3 sphere_normal(const Sphere& sphere, Point3 p) {
    return normalize(p - sphere.center);
}

} // namespace kdpack
