// The --mode ao shading: ambient occlusion plus one point light with a shadow ray, on a grey
// diffuse material. The shading functions only read primary hits and occlusion answers;
// AoShader traces a tile's secondary rays as one occlusion stream.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "backend.hpp"
#include "image.hpp"
#include "integrator.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"
#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::render {

/// The lighting set-up, the same for every pixel.
struct Lighting {
    Point3 light;             ///< point light position
    bool shadows = true;      ///< trace shadow rays (false for an eye light: nothing to hide)
    int ao_samples = 8;       ///< AO rays per primary hit
    float ao_radius = 1.0f;   ///< AO ray length (world units)
    float ray_offset = 1e-4f; ///< secondary ray origins move this far along the normal
};

/// A primary hit ready to shade.
struct SurfacePoint {
    Point3 position;        ///< on the triangle, from the hit's barycentrics
    Vec3 normal;            ///< unit geometric normal, turned to face the primary ray
    float cos_light = 0.0f; ///< dot(normal, direction to the light), or 0 below the horizon
};

/// The shading point of `hit` (valid) of primary ray `ray` on `mesh`.
SurfacePoint surface_at(const tools::Mesh& mesh, const Ray& ray, const Hit& hit,
                        const Lighting& lighting);

/// Appends the secondary rays of one surface point to `out` (which has room): the shadow ray
/// (if lighting.shadows and the light is above the horizon) and then lighting.ao_samples
/// cosine-distributed AO rays drawn from `seed`. Returns the number of rays written.
int secondary_rays(const SurfacePoint& point, const Lighting& lighting, std::uint64_t seed,
                   std::span<Ray> out);

/// Most rays secondary_rays() writes for one point.
inline int max_secondary_rays(const Lighting& lighting) {
    return 1 + lighting.ao_samples;
}

/// The radiance of a surface point from the occlusion answers of its secondary rays, in the
/// order secondary_rays() wrote them.
Rgb shade(const SurfacePoint& point, const Lighting& lighting,
          std::span<const std::uint8_t> occluded);

/// What a primary ray that hits nothing sees (uniform: the AO sky and the path tracer's sky
/// are not drawn).
Rgb background();

/// Shades a tile's primary hits with AO and the point light; one per thread (it keeps its
/// buffers).
class AoShader {
  public:
    /// `meshes[g]` is geometry g (the shading point is recomputed from its triangle).
    AoShader(const Lighting& lighting, std::span<const tools::Mesh> meshes,
             const TraceBackend& backend)
        : lighting_(lighting), meshes_(meshes), backend_(backend) {}

    /// Adds the shade of every hit in `hits` (sample `sample` of its pixel) to
    /// sums[hit.local]. Returns the number of rays traced (shadow and AO).
    std::uint64_t trace(std::span<const PrimaryHit> hits, int sample, std::span<Rgb> sums);

  private:
    const Lighting& lighting_;
    std::span<const tools::Mesh> meshes_;
    const TraceBackend& backend_;
    std::vector<SurfacePoint> points_;
    std::vector<int> first_ray_; // point i's rays: [first_ray_[i], first_ray_[i + 1])
    std::vector<Ray> rays_;
    std::vector<std::uint8_t> occluded_;
};

} // namespace kdpack::render
