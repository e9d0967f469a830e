// TEMPORARY: the pieces the support library (benchmarks/support: procedural default scene,
// camera and view table, workload generators, Embree adapter; accel/include/kdpack/parallel.hpp:
// the shared tile scheduler) is about to provide. Deleted as soon as those land.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/ray.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::bench::interim {

/// Dynamic tiles over `threads` threads (the caller is one of them): body(begin, end).
template <class Body>
void parallel_for_tiles(std::size_t count, std::size_t tile, int threads, Body&& body);

/// FTZ and DAZ in the calling thread's MXCSR.
void enable_ftz_daz();

struct Camera {
    Point3 eye;
    Vec3 forward, right, up;
    float tan_half_fov = 0.5f;
    static Camera look_at(Point3 eye, Point3 target, float vfov_deg);
    /// The ray through image position (px, py) of a width x height image (y down).
    Ray ray(float px, float py, int width, int height) const;
};

struct View {
    Point3 eye, target;
    float vfov_deg = 60.0f;
};
/// The view of a shared scene by file stem, or one framing `bounds` for anything else.
View view_for(const std::string& stem, const Box3& bounds);

/// Terrain heightfield of 512 x 512 quads (524,288 triangles).
tools::Mesh default_scene();

/// Unit geometric normal of triangle `prim` (z for a degenerate one).
Vec3 unit_normal(const tools::Mesh& mesh, std::uint32_t prim);
/// Cosine-distributed direction about unit `n`.
Vec3 cosine_direction(Vec3 n, tools::Rng& rng);

} // namespace kdpack::bench::interim

#include <algorithm>
#include <atomic>
#include <thread>

namespace kdpack::bench::interim {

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

} // namespace kdpack::bench::interim
