// A small diffuse path tracer on top of a tile's primary hits. At every path vertex a shadow
// ray to the point light (next-event estimation); then, up to `bounces` times, a
// cosine-distributed bounce ray whose hit is the next vertex and whose miss sees the uniform
// sky. Materials are grey Lambertian, one albedo per geometry (albedo_of). Normals are the
// hits' geometric normals Ng, turned to face the ray. All shadow rays of a tile's vertices at
// one depth go to the backend as one occlusion stream, all its bounce rays as one closest-hit
// stream.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "backend.hpp"
#include "integrator.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::render {

/// The light and material set-up of a path-traced render, the same for every pixel.
struct PathSettings {
    int bounces = 2;            ///< bounce rays per path after the primary hit
    Point3 light;               ///< point light position
    float light_intensity = 1;  ///< its radiant intensity (radiance x area units per steradian)
    float sky_radiance = 0.15f; ///< radiance of the uniform sky a bounce ray that escapes sees
    float ray_offset = 1e-4f;   ///< secondary ray origins move this far along the normal
    /// Most radiance one shadow ray of a bounce vertex (not the primary hit) may add: a bounce
    /// that lands next to the point light would add a huge 1 / r^2 term to one pixel (a
    /// firefly); clamping it trades a little energy near the light for a clean image.
    float max_indirect = 0.5f;
};

/// The grey albedo of geometry `geom_id`: a fixed palette of 6 values in [0.35, 0.8],
/// repeating, so that neighbouring geometries of a scene are told apart.
float albedo_of(std::uint32_t geom_id);

/// Traces paths from primary hits; one per thread (it keeps its buffers).
class PathTracer {
  public:
    PathTracer(const PathSettings& settings, const TraceBackend& backend)
        : settings_(settings), backend_(backend) {}

    /// Adds the radiance of the path of every hit in `hits` (sample `sample` of its pixel) to
    /// sums[hit.local]. Returns the number of rays traced (shadow and bounce).
    std::uint64_t trace(std::span<const PrimaryHit> hits, int sample, std::span<Rgb> sums);

  private:
    struct Vertex {
        int local = 0;
        float throughput = 1.0f; // product of the albedos so far (cosine sampling cancels the rest)
        Ray ray;
        Hit hit;
        tools::Rng rng{0};
    };
    /// The shadow rays and bounce rays of the vertices in `vertices_`, which are at path depth
    /// `depth` (0: the primary hits).
    std::uint64_t step(int depth, std::span<Rgb> sums);

    const PathSettings& settings_;
    const TraceBackend& backend_;
    std::vector<Vertex> vertices_, next_;
    std::vector<Ray> shadow_rays_, bounce_rays_;
    std::vector<float> shadow_radiance_; // what an unoccluded shadow ray adds
    std::vector<int> shadow_pixel_;
    std::vector<std::uint8_t> occluded_;
    std::vector<Hit> bounce_hits_;
};

} // namespace kdpack::render
