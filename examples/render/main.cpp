// kdpack-render: a small renderer whose hot loop is kdpack (see docs/embedding.md). Loads one
// or several mesh files as the geometries of one scene, builds kdpack (and Embree for
// --backend embree / --diff), path-traces it (or renders ambient occlusion) with a point
// light, writes a PNG and prints time and rays/s.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "debug_views.hpp"
#include "embree_backend.hpp"
#include "image_diff.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_backend.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/workloads.hpp"
#include "lighting.hpp"
#include "options.hpp"
#include "render_loop.hpp"

namespace kdpack::render {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void print_result(const RenderResult& r, std::string_view backend,
                  const std::filesystem::path& path) {
    const std::uint64_t rays = r.primary_rays + r.secondary_rays;
    std::printf("%s: %.3f s, %llu rays (%llu primary, %llu secondary), %.2f Mrays/s -> %s\n",
                std::string(backend).c_str(), r.seconds, static_cast<unsigned long long>(rays),
                static_cast<unsigned long long>(r.primary_rays),
                static_cast<unsigned long long>(r.secondary_rays),
                r.seconds > 0.0 ? rays / r.seconds * 1e-6 : 0.0, path.c_str());
}

// The scene's geometries: the --scene files in order, or the built-in procedural scene.
struct LoadedScene {
    std::vector<tools::Mesh> meshes;
    std::vector<SceneGeometry> geometries; ///< views of `meshes`, geom_id = index
    std::string name;                      ///< the camera table's key: "a+b" for several
    Box3 bounds;
};

LoadedScene load_scene(const RenderOptions& options) {
    LoadedScene scene;
    if (options.scenes.empty()) scene.meshes.push_back(tools::default_scene());
    for (const std::filesystem::path& file : options.scenes)
        scene.meshes.push_back(tools::load_mesh(file));
    for (const tools::Mesh& mesh : scene.meshes) {
        scene.geometries.push_back({mesh.view()});
        scene.name += (scene.name.empty() ? "" : "+") + mesh.name;
        scene.bounds.extend(mesh.bounds());
    }
    return scene;
}

// `probe` places the light (lighting.hpp): with --diff both renders get the same job.
RenderJob make_job(const RenderOptions& options, const LoadedScene& scene,
                   const TraceBackend& probe) {
    const Box3& bounds = scene.bounds;
    RenderJob job;
    job.meshes = scene.meshes;
    // The benchmark's view of a known scene (the camera table), a view that frames the bounds
    // of any other, unless --camera overrides it.
    job.view = options.camera.empty() ? tools::view_for(scene.name, bounds)
                                      : tools::parse_view(options.camera);
    job.width = options.width;
    job.height = options.height;
    job.spp = options.spp;
    job.threads = options.threads;
    job.kind = options.kind;
    job.mode = options.mode;
    const bool point = options.light == LightKind::point;
    const PointLight light =
        point ? point_light_for(job.view, bounds, probe) : light_at(job.view.eye, job.view);
    // Offsets and AO length as in the benchmark's shadow and AO workloads.
    job.path.bounces = options.bounces;
    job.path.light = light.position;
    job.path.light_intensity = light.intensity;
    job.path.ray_offset = tools::offset_epsilon(bounds);
    job.exposure = options.exposure;
    job.lighting.ao_samples = options.ao_samples;
    job.lighting.ao_radius = tools::ao_distance(bounds);
    job.lighting.ray_offset = tools::offset_epsilon(bounds);
    job.lighting.shadows = point;
    job.lighting.light = light.position;
    return job;
}

void print_setup(const RenderJob& job) {
    std::printf("view: %s (--camera=%s)\n", tools::describe(job.view).c_str(),
                tools::to_argument(job.view).c_str());
    const Point3 light = job.path.light;
    if (job.mode == ShadingMode::path)
        std::printf("shading: path tracing, %d bounce(s), light at (%g, %g, %g)\n",
                    job.path.bounces, light.x, light.y, light.z);
    else
        std::printf("shading: AO (%d rays per hit) and light at (%g, %g, %g)\n",
                    job.lighting.ao_samples, light.x, light.y, light.z);
}

void render_steps(const Scene& scene, const RenderJob& job, const std::filesystem::path& out) {
    StepSummary summary;
    write_png(out, render_step_heat_map(scene, job, summary));
    std::printf("steps (inner nodes + leaves) per pixel: min %llu, mean %.1f, max %llu; "
                "colours: 0 black .. %llu yellow (99th percentile); %.3f s -> %s\n",
                static_cast<unsigned long long>(summary.min), summary.mean,
                static_cast<unsigned long long>(summary.max),
                static_cast<unsigned long long>(summary.scale), summary.seconds, out.c_str());
}

RenderResult render_to(const RenderJob& job, const TraceBackend& backend, bool progress,
                       const std::filesystem::path& out) {
    RenderResult result = render(job, backend, progress);
    write_png(out, result.image);
    print_result(result, backend.name(), out);
    return result;
}

// Why two renders differ: pixels whose primary rays found different triangles (edge ties,
// rounding at silhouettes; the triangle is geom_id and prim_id) against pixels that agree
// there but whose secondary rays did not.
void print_diff(const RenderResult& a, const RenderResult& b, const std::filesystem::path& out) {
    const ImageDiff diff = compare_images(a.image, b.image);
    write_png(out, diff.picture);
    std::size_t prim_differs = 0, prim_differs_in_diff = 0;
    const std::vector<std::uint8_t> bytes_a = encode_srgb8(a.image),
                                    bytes_b = encode_srgb8(b.image);
    for (std::size_t i = 0; i < a.primary_hits.size(); ++i) {
        if (a.primary_hits[i] == b.primary_hits[i]) continue;
        ++prim_differs;
        if (std::memcmp(&bytes_a[3 * i], &bytes_b[3 * i], 3) != 0) ++prim_differs_in_diff;
    }
    std::printf("diff: %zu of %zu pixels differ (%.4f %%), %zu by more than 8/255, max %d/255 "
                "-> %s\n",
                diff.differing, diff.pixels, 100.0 * diff.differing / double(diff.pixels),
                diff.differing_over_8, diff.max_difference, out.c_str());
    std::printf("diff: %zu pixels have a different primary triangle (%zu of them differ in "
                "colour); the other %zu differing pixels differ in secondary rays only\n",
                prim_differs, prim_differs_in_diff, diff.differing - prim_differs_in_diff);
}

int run(const RenderOptions& options) {
    auto start = std::chrono::steady_clock::now();
    const LoadedScene loaded = load_scene(options);
    for (std::size_t g = 0; g < loaded.meshes.size(); ++g)
        std::printf("scene: geom_id %zu: %s\n", g, tools::describe(loaded.meshes[g]).c_str());
    std::printf("scene: %zu geometr%s (loaded in %.2f s)\n", loaded.meshes.size(),
                loaded.meshes.size() == 1 ? "y" : "ies", seconds_since(start));
    const bool use_kdpack = options.backend == BackendKind::kdpack || options.diff;
    const bool use_embree = (options.backend == BackendKind::embree || options.diff) &&
                            options.kind != ImageKind::steps;
    std::optional<Scene> scene;
    std::optional<KdpackBackend> kdpack;
    if (use_kdpack) {
        start = std::chrono::steady_clock::now();
        scene.emplace(std::span<const SceneGeometry>(loaded.geometries));
        kdpack.emplace(*scene);
        std::printf("kdpack build: %.2f s, isa %s\n", seconds_since(start),
                    std::string(isa_name(scene->isa())).c_str());
    }
    std::optional<EmbreeBackend> embree;
    if (use_embree) {
        embree.emplace(loaded.geometries);
        std::printf("embree build: %.2f s (HIGH quality, ROBUST)\n", embree->build_ms() * 1e-3);
    }
    const TraceBackend& first = kdpack ? static_cast<const TraceBackend&>(*kdpack) : *embree;
    const RenderJob job = make_job(options, loaded, first);
    print_setup(job);
    if (options.kind == ImageKind::steps) {
        render_steps(*scene, job, options.output);
        return 0;
    }
    if (!options.diff) {
        render_to(job, first, options.progress, options.output);
        return 0;
    }
    const RenderResult ours = render_to(job, *kdpack, options.progress, options.output);
    const RenderResult theirs =
        render_to(job, *embree, options.progress, with_suffix(options.output, "-embree"));
    print_diff(ours, theirs, with_suffix(options.output, "-diff"));
    return 0;
}

} // namespace
} // namespace kdpack::render

int main(int argc, char** argv) {
    try {
        const auto options = kdpack::render::parse_options(argc, argv);
        if (!options) return 0;
        return kdpack::render::run(*options);
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "kdpack-render: %s (see --help)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-render: %s\n", e.what());
        return 1;
    }
}
