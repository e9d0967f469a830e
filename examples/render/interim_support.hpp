// TEMPORARY: the pinhole camera the support library (kdpack_tools/camera.hpp) is about to
// provide, with its per-scene view table. Deleted as soon as that lands.
#pragma once

#include <algorithm>
#include <cmath>

#include "kdpack/box.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack::render {

struct InterimCamera {
    Point3 eye{0, 0, 0};
    Vec3 forward{0, 0, -1}, right{1, 0, 0}, up{0, 1, 0};
    float tan_half_fov = 0.5f;

    static InterimCamera look_at(Point3 eye, Point3 target, Vec3 world_up, float vfov_deg) {
        InterimCamera c;
        c.eye = eye;
        c.forward = normalize(target - eye);
        c.right = normalize(cross(c.forward, world_up));
        c.up = cross(c.right, c.forward);
        c.tan_half_fov = std::tan(vfov_deg * 3.14159265f / 360.0f);
        return c;
    }
    Ray ray(float px, float py, int width, int height) const {
        const float aspect = float(width) / float(height);
        const float sx = (2.0f * px / width - 1.0f) * tan_half_fov * aspect;
        const float sy = (1.0f - 2.0f * py / height) * tan_half_fov;
        return Ray::half_line(eye, normalize(forward + sx * right + sy * up));
    }
};

} // namespace kdpack::render
