// Making arbitrary rays safe for Debian's Embree 3.13 build, which has assertions enabled and
// aborts the process on a ray it considers invalid (../shared/EMBREE_NOTES.md). Embree's check
// (Ray::valid() in kernels/common/ray.h) wants every origin and direction component within
// +-1.844e18 (FLT_LARGE; NaN fails), tnear and tfar not NaN, and separately tnear >= 0.
// Header-only and independent of Embree, so it is tested and usable without it.
#pragma once

#include <cmath>

#include "kdpack/ray.hpp"

namespace kdpack::tools {

/// Embree's FLT_LARGE: the largest origin or direction component it accepts.
inline constexpr float kEmbreeLargest = 1.844e18f;

/// Makes `ray` safe to hand to Embree and returns true if it had to change it:
/// - an origin or direction component that is NaN or beyond +-kEmbreeLargest (which includes
///   +-inf), or a NaN tmin or tmax, makes the ray untraceable: it becomes the "dead" ray
///   origin (0,0,0), direction (0,0,1), window [1, 0], which misses (empty window) and whose
///   tfar = 0 is never mistaken for Embree's occlusion mark (-inf);
/// - a negative tmin (a line, or a ray starting behind its origin) is clamped to 0: Embree
///   cannot trace behind the origin, so hits at t < 0 are lost by design;
/// - a zero direction or tmin > tmax are left alone: Embree reports a miss for them.
/// kdpack itself needs none of this: it defines all these rays as misses (docs/robustness.md).
inline bool sanitize_for_embree(Ray& ray) {
    auto bad = [](float c) { return !(std::fabs(c) <= kEmbreeLargest); }; // true for NaN
    const bool untraceable = bad(ray.origin.x) || bad(ray.origin.y) || bad(ray.origin.z) ||
                             bad(ray.direction.x) || bad(ray.direction.y) || bad(ray.direction.z) ||
                             std::isnan(ray.tmin) || std::isnan(ray.tmax);
    if (untraceable) {
        ray = Ray{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 1.0f, 0.0f};
        return true;
    }
    if (ray.tmin < 0.0f) {
        ray.tmin = 0.0f;
        return true;
    }
    return false;
}

} // namespace kdpack::tools
