#include "workloads.hpp"

#include <stdexcept>

#include "kdpack_tools/embree_ray.hpp"
#include "kdpack_tools/pixel_order.hpp"
#include "kdpack_tools/workloads.hpp"

namespace kdpack::bench {

namespace {

/// Embree's Debian build asserts on NaN/Inf rays and tnear < 0: the shared buffer is cleaned
/// once, so both engines trace exactly the same rays.
void clean_for_embree(std::vector<Ray>& rays) {
    for (Ray& r : rays)
        tools::sanitize_for_embree(r);
}

// Seeds of the random directions: fixed, so every run (and every engine) traces the same rays.
constexpr std::uint64_t kAoSeed = 0x6b64706163616f31ull;
constexpr std::uint64_t kDiffuseSeed = 0x6b64706163646631ull;

} // namespace

PrimaryWorkload primary_workload(const BenchScene& scene, const Options& options) {
    PrimaryWorkload p;
    p.workload = {"primary", true, true, {}};
    p.pixel = tools::tiled_pixel_order(options.width, options.height);
    const auto width = static_cast<std::size_t>(options.width);
    const auto height = static_cast<std::size_t>(options.height);
    const tools::PinholeCamera camera(scene.view, float(options.width) / float(options.height));
    p.workload.rays.reserve(p.pixel.size());
    for (const std::uint32_t pixel : p.pixel)
        p.workload.rays.push_back(camera.pixel_ray(pixel % width, pixel / width, width, height));
    clean_for_embree(p.workload.rays);
    return p;
}

Workload secondary_workload(const std::string& name, const BenchScene& scene,
                            const PrimaryWorkload& primary, std::span<const Hit> primary_hits) {
    const std::vector<SceneGeometry> geometries = scene.geometries();
    const std::span<const Ray> eye_rays = primary.workload.rays;
    const float epsilon = tools::offset_epsilon(scene.bounds);
    tools::SecondaryRays generated;
    if (name == "shadow") {
        generated = tools::shadow_rays(geometries, eye_rays, primary_hits,
                                       tools::default_light(scene.bounds), epsilon);
    } else if (name == "ao") {
        generated = tools::ao_rays(geometries, eye_rays, primary_hits, epsilon,
                                   tools::ao_distance(scene.bounds), kAoSeed, 8);
    } else if (name == "diffuse") {
        generated = tools::diffuse_rays(geometries, eye_rays, primary_hits, epsilon, kDiffuseSeed);
    } else {
        throw std::invalid_argument("unknown secondary workload " + name);
    }
    Workload w{name, name == "diffuse", false, std::move(generated.rays)};
    clean_for_embree(w.rays);
    return w;
}

} // namespace kdpack::bench
