#include "lighting.hpp"

#include <algorithm>
#include <cmath>

namespace kdpack::render {

namespace {

// Irradiance at the reference point (lighting.hpp): with the path tracer's sky
// (PathSettings::sky_radiance) a lit grey surface there comes out in the upper mid-tones of the
// tone curve at exposure 1. Inside a room half of it: the walls, nearer to the light than the
// floor, and their interreflections brighten the room about twice as much again.
constexpr float kIrradianceOutside = 1.0f;
constexpr float kIrradianceInside = 0.5f;

// How far `from` (inside `bounds`) is from the bounds' boundary along unit `direction`.
float distance_to_boundary(const Box3& bounds, Point3 from, Vec3 direction) {
    float t = kInfinity;
    for (int axis = 0; axis < 3; ++axis) {
        if (direction[axis] > 0.0f)
            t = std::min(t, (bounds.hi[axis] - from[axis]) / direction[axis]);
        if (direction[axis] < 0.0f)
            t = std::min(t, (bounds.lo[axis] - from[axis]) / direction[axis]);
    }
    return t;
}

// The distance to the first hit of the ray from `from` along `direction`, or to the bounds'
// boundary when it escapes.
float probe_distance(const TraceBackend& probe, const Box3& bounds, Point3 from, Vec3 direction) {
    const Ray ray = Ray::half_line(from, direction);
    Hit hit;
    probe.intersect(std::span(&ray, 1), std::span(&hit, 1));
    const float t = hit.valid() ? hit.t : distance_to_boundary(bounds, from, direction);
    return std::max(t, 0.0f); // negative only for a look-at point far outside the bounds
}

float intensity_for(float irradiance, float reference_distance) {
    return irradiance * std::max(reference_distance * reference_distance, 1e-12f);
}

} // namespace

PointLight point_light_for(const tools::View& view, const Box3& bounds, const TraceBackend& probe) {
    const Vec3 up = normalize(view.up);
    if (!bounds.contains(view.eye)) {
        const Vec3 back = view.eye - view.look_at;
        const Vec3 left = normalize(cross(back, up)); // (eye - look_at) x up points left
        return light_at(view.eye + 0.5f * back + length(back) * (1.0f * up + 0.7f * left), view);
    }
    const Point3 middle = lerp(view.eye, view.look_at, 0.5f);
    const float rise = 0.5f * probe_distance(probe, bounds, middle, up);
    const float drop = probe_distance(probe, bounds, middle, -up);
    return {middle + rise * up, intensity_for(kIrradianceInside, rise + drop)};
}

PointLight light_at(Point3 position, const tools::View& view) {
    return {position, intensity_for(kIrradianceOutside, length(position - view.look_at))};
}

} // namespace kdpack::render
