// What the render loop hands the shading of a tile: every primary hit of one sample, in
// packet order, and the per-pixel sums their radiance is added to. The two integrators
// (shading.hpp: ambient occlusion, path_tracer.hpp: diffuse path tracing) trace all their rays
// of the tile through the backend's stream calls.
#pragma once

#include <cstdint>
#include <span>

#include "image.hpp"
#include "kdpack/ray.hpp"

namespace kdpack::render {

/// One primary ray that hit something.
struct PrimaryHit {
    int local = 0;           ///< tile-local pixel (y * tile width + x): where its radiance goes
    std::uint64_t pixel = 0; ///< image pixel index, the seed of its random numbers
    Ray ray;                 ///< as traced (unit direction, from the eye)
    Hit hit;                 ///< valid
};

/// The seed of a pixel's random stream `stream` for sample `sample`: the same numbers for the
/// same pixel and sample whichever backend traces, so renders repeat bit for bit and two
/// backends' images differ only where their hits do. Streams: 0 pixel jitter, 1 AO rays,
/// 2 path directions.
inline std::uint64_t pixel_seed(std::uint64_t pixel, int sample, std::uint64_t stream) {
    return (pixel << 24 | std::uint64_t(sample) << 2 | stream) * 0x9e3779b97f4a7c15ull;
}

/// The unit geometric normal of `hit` (from its Ng) turned to face `ray`; -direction for a
/// zero Ng, which a hit never has (zero-area triangles are skipped by both backends). Zero
/// components are +0: kdpack and Embree may give the same normal with zeros of either sign,
/// and the sign of z picks the orthonormal basis of tools::cosine_direction (x + 0 is +0).
inline Vec3 facing_normal(const Ray& ray, const Hit& hit) {
    const float len = length(hit.Ng);
    if (!(len > 0.0f)) return -normalize(ray.direction);
    Vec3 n = (1.0f / len) * hit.Ng;
    if (dot(n, ray.direction) > 0.0f) n = -n;
    return {n.x + 0.0f, n.y + 0.0f, n.z + 0.0f};
}

} // namespace kdpack::render
