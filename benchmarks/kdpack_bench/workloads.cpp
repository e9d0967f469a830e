#include "workloads.hpp"

#include <cmath>
#include <stdexcept>

#include "kdpack_tools/embree_ray.hpp"
#include "pixel_order.hpp"

namespace kdpack::bench {

namespace {

/// Embree's Debian build asserts on NaN/Inf rays and tnear < 0: the shared buffer is cleaned
/// once, so both engines trace exactly the same rays.
void clean_for_embree(std::vector<Ray>& rays) {
    for (Ray& r : rays)
        tools::sanitize_for_embree(r);
}

/// The point light of the shadow rays: above the middle of the scene, inside its bounds.
Point3 light_position(const BenchScene& scene) {
    const Box3& b = scene.bounds;
    return {0.5f * (b.lo.x + b.hi.x), b.lo.y + 0.8f * (b.hi.y - b.lo.y), 0.5f * (b.lo.z + b.hi.z)};
}

} // namespace

PrimaryWorkload primary_workload(const BenchScene& scene, const Options& options) {
    PrimaryWorkload p;
    p.workload = {"primary", true, true, {}};
    p.pixel = tiled_pixel_order(options.width, options.height);
    p.workload.rays.reserve(p.pixel.size());
    for (const std::uint32_t pixel : p.pixel) {
        const int x = static_cast<int>(pixel % static_cast<std::uint32_t>(options.width));
        const int y = static_cast<int>(pixel / static_cast<std::uint32_t>(options.width));
        p.workload.rays.push_back(
            scene.camera.ray(float(x) + 0.5f, float(y) + 0.5f, options.width, options.height));
    }
    clean_for_embree(p.workload.rays);
    return p;
}

Workload secondary_workload(const std::string& name, const BenchScene& scene,
                            const PrimaryWorkload& primary, const TraceResults& primary_hits) {
    Workload w;
    w.name = name;
    w.closest_hit = name == "diffuse";
    w.coherent = false;
    const int per_hit = name == "ao" ? 8 : 1;
    if (name != "shadow" && name != "ao" && name != "diffuse")
        throw std::invalid_argument("unknown secondary workload " + name);
    // Origins are lifted off the surface by a length far above float rounding at the scene's
    // scale, so that no engine finds the surface the ray starts on.
    const float lift = static_cast<float>(1e-5 * scene.diagonal);
    const float ao_range = static_cast<float>(0.05 * scene.diagonal);
    const Point3 light = light_position(scene);
    tools::Rng rng(0x6b6470616b62656eull + static_cast<std::uint64_t>(per_hit) * 977 + name.size());
    const std::vector<Ray>& rays = primary.workload.rays;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!primary_hits.hit(i)) continue;
        const Ray& eye_ray = rays[i];
        Vec3 n = interim::unit_normal(scene.mesh, primary_hits.prim[i]);
        if (dot(n, eye_ray.direction) > 0.0f) n = -n; // the side the eye ray came from
        const Point3 origin = eye_ray.at(primary_hits.t[i]) + lift * n;
        if (name == "shadow") {
            w.rays.push_back(Ray::segment(origin, light));
        } else {
            for (int k = 0; k < per_hit; ++k) {
                Ray r = Ray::half_line(origin, interim::cosine_direction(n, rng));
                if (name == "ao") r.tmax = ao_range;
                w.rays.push_back(r);
            }
        }
    }
    clean_for_embree(w.rays);
    return w;
}

} // namespace kdpack::bench
