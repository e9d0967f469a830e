// kdpack-render: a small renderer whose hot loop is kdpack (see examples/README in
// docs/embedding.md). Loads a scene, builds kdpack (and Embree for --backend embree / --diff),
// renders ambient occlusion plus a point light, writes a PNG and prints time and rays/s.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "debug_views.hpp"
#include "interim_support.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_backend.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "options.hpp"
#include "png_output.hpp"
#include "progress.hpp"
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

// "ex,ey,ez,tx,ty,tz[,fov]" -> camera (TEMPORARY: the support library's view parser replaces it).
InterimCamera parse_camera(const std::string& text) {
    float v[7] = {0, 0, 0, 0, 0, 0, 50};
    int n = 0;
    std::size_t pos = 0;
    while (n < 7 && pos <= text.size()) {
        const std::size_t comma = std::min(text.find(',', pos), text.size());
        v[n++] = std::stof(text.substr(pos, comma - pos));
        pos = comma + 1;
    }
    if (n < 6) throw std::invalid_argument("--camera needs ex,ey,ez,tx,ty,tz[,fov]");
    return InterimCamera::look_at({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {0, 1, 0}, v[6]);
}

int run(const RenderOptions& options) {
    auto start = std::chrono::steady_clock::now();
    const tools::Mesh mesh = tools::load_mesh(options.scene);
    std::printf("scene: %s (loaded in %.2f s)\n", tools::describe(mesh).c_str(),
                seconds_since(start));
    start = std::chrono::steady_clock::now();
    const Scene scene(mesh.view());
    std::printf("kdpack build: %.2f s, isa %s\n", seconds_since(start),
                std::string(isa_name(scene.isa())).c_str());

    const Box3 bounds = mesh.bounds();
    const float diagonal = length(bounds.diagonal());
    RenderJob job;
    job.mesh = &mesh;
    job.camera = options.camera.empty()
                     ? InterimCamera::look_at(bounds.center() + 0.8f * bounds.diagonal(),
                                              bounds.center(), {0, 1, 0}, 50.0f)
                     : parse_camera(options.camera);
    job.width = options.width;
    job.height = options.height;
    job.spp = options.spp;
    job.threads = options.threads;
    job.view = options.view;
    job.lighting.ao_samples = options.ao_samples;
    job.lighting.ao_radius = 0.05f * diagonal;
    job.lighting.ray_offset = 1e-4f * diagonal;
    job.lighting.shadows = options.light == LightKind::point;
    // Point light: above the middle of the scene, under the ceiling of interiors (y is up
    // in every shared scene).
    job.lighting.light = options.light == LightKind::point
                             ? bounds.center() + Vec3{0.0f, 0.4f * bounds.diagonal().y, 0.0f}
                             : job.camera.eye;

    if (options.view == View::steps) {
        StepSummary summary;
        const Image image = render_step_heat_map(scene, job, summary);
        write_png(options.output, image);
        std::printf("steps (inner nodes + leaves) per pixel: min %llu, mean %.1f, max %llu; "
                    "colours: 0 black .. %llu yellow (99th percentile); %.3f s -> %s\n",
                    static_cast<unsigned long long>(summary.min), summary.mean,
                    static_cast<unsigned long long>(summary.max),
                    static_cast<unsigned long long>(summary.scale), summary.seconds,
                    options.output.c_str());
        return 0;
    }
    const KdpackBackend kdpack(scene);
    const std::size_t tiles = std::size_t((job.width + 15) / 16) * ((job.height + 15) / 16);
    Progress progress("kdpack", tiles, options.progress);
    const RenderResult result = render(job, kdpack, progress);
    write_png(options.output, result.image);
    print_result(result, kdpack.name(), options.output);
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
