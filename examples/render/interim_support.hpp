// TEMPORARY: the pinhole camera and 2-thread tile loop the support library
// (benchmarks/support, accel/include/kdpack/parallel.hpp) is about to provide. Deleted as
// soon as those land; nothing else here.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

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

template <class Body>
void parallel_for_tiles(std::size_t count, std::size_t tile, int threads, Body&& body) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (;;) {
            const std::size_t begin = next.fetch_add(tile);
            if (begin >= count) return;
            body(begin, std::min(count, begin + tile));
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
        pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool)
        t.join();
}

} // namespace kdpack::render
