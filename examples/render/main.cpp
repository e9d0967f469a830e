// kdpack-render: a small renderer whose hot loop is kdpack (see examples/README in
// docs/embedding.md). Loads a scene, builds kdpack (and Embree for --backend embree / --diff),
// renders ambient occlusion plus a point light, writes a PNG and prints time and rays/s.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <string>

#include "debug_views.hpp"
#include "embree_backend.hpp"
#include "image_diff.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_backend.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/workloads.hpp"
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
    std::printf("%s: %.3f s, %llu rays (%llu primary, %llu shadow+AO), %.2f Mrays/s -> %s\n",
                std::string(backend).c_str(), r.seconds, static_cast<unsigned long long>(rays),
                static_cast<unsigned long long>(r.primary_rays),
                static_cast<unsigned long long>(r.secondary_rays),
                r.seconds > 0.0 ? rays / r.seconds * 1e-6 : 0.0, path.c_str());
}

RenderJob make_job(const RenderOptions& options, const tools::Mesh& mesh) {
    const Box3 bounds = mesh.bounds();
    RenderJob job;
    job.mesh = &mesh;
    // The benchmark's view of the scene (the camera table), unless --camera overrides it.
    job.view = options.camera.empty() ? tools::view_for(mesh.name, bounds)
                                      : tools::parse_view(options.camera);
    job.width = options.width;
    job.height = options.height;
    job.spp = options.spp;
    job.threads = options.threads;
    job.kind = options.kind;
    // Offsets, AO length and light as in the benchmark's shadow and AO workloads.
    job.lighting.ao_samples = options.ao_samples;
    job.lighting.ao_radius = tools::ao_distance(bounds);
    job.lighting.ray_offset = tools::offset_epsilon(bounds);
    job.lighting.shadows = options.light == LightKind::point;
    job.lighting.light =
        options.light == LightKind::point ? tools::default_light(bounds) : job.view.eye;
    return job;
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
// rounding at silhouettes) against pixels that agree there but whose shadow/AO rays did not.
void print_diff(const RenderResult& a, const RenderResult& b, const std::filesystem::path& out) {
    const ImageDiff diff = compare_images(a.image, b.image);
    write_png(out, diff.picture);
    std::size_t prim_differs = 0, prim_differs_in_diff = 0;
    const std::vector<std::uint8_t> bytes_a = encode_srgb8(a.image),
                                    bytes_b = encode_srgb8(b.image);
    for (std::size_t i = 0; i < a.primary_prims.size(); ++i) {
        if (a.primary_prims[i] == b.primary_prims[i]) continue;
        ++prim_differs;
        if (std::memcmp(&bytes_a[3 * i], &bytes_b[3 * i], 3) != 0) ++prim_differs_in_diff;
    }
    std::printf("diff: %zu of %zu pixels differ (%.4f %%), %zu by more than 8/255, max %d/255 "
                "-> %s\n",
                diff.differing, diff.pixels, 100.0 * diff.differing / double(diff.pixels),
                diff.differing_over_8, diff.max_difference, out.c_str());
    std::printf("diff: %zu pixels have a different primary triangle (%zu of them differ in "
                "colour); the other %zu differing pixels differ in shadow/AO rays only\n",
                prim_differs, prim_differs_in_diff, diff.differing - prim_differs_in_diff);
}

int run(const RenderOptions& options) {
    auto start = std::chrono::steady_clock::now();
    const tools::Mesh mesh =
        options.scene.empty() ? tools::default_scene() : tools::load_mesh(options.scene);
    std::printf("scene: %s (loaded in %.2f s)\n", tools::describe(mesh).c_str(),
                seconds_since(start));
    const RenderJob job = make_job(options, mesh);
    std::printf("view: %s (--camera=%s)\n", tools::describe(job.view).c_str(),
                tools::to_argument(job.view).c_str());
    const bool use_kdpack = options.backend == BackendKind::kdpack || options.diff;
    const bool use_embree = options.backend == BackendKind::embree || options.diff;

    std::optional<Scene> scene;
    if (use_kdpack) {
        start = std::chrono::steady_clock::now();
        scene.emplace(mesh.view());
        std::printf("kdpack build: %.2f s, isa %s\n", seconds_since(start),
                    std::string(isa_name(scene->isa())).c_str());
    }
    if (options.kind == ImageKind::steps) {
        render_steps(*scene, job, options.output);
        return 0;
    }
    std::optional<EmbreeBackend> embree;
    if (use_embree) {
        embree.emplace(mesh.view());
        std::printf("embree build: %.2f s (HIGH quality, ROBUST)\n", embree->build_ms() * 1e-3);
    }
    if (!options.diff) {
        if (scene)
            render_to(job, KdpackBackend(*scene), options.progress, options.output);
        else
            render_to(job, *embree, options.progress, options.output);
        return 0;
    }
    const RenderResult ours =
        render_to(job, KdpackBackend(*scene), options.progress, options.output);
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
