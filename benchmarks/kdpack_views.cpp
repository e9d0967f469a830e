// kdpack-views: renders every table view (camera.hpp) of the shared scenes and the default
// scene as a small grey PNG (facing ratio |n . d|, darkened with distance), so that the views
// can be checked by eye. Uses kdpack's own Scene for the primary rays.
//   kdpack-views [--out] OUT_DIR [[--size] SIZE [[--scene] MESH_FILE [[--camera] CAMERA]]]
// SIZE: image width and height in [1, 4096] (default 256). With MESH_FILE only that mesh is
// rendered, from its table view or from CAMERA ("ex,ey,ez,lx,ly,lz,fov", as --camera of
// kdpack-bench). Exit status: 0 done, 1 a scene failed to load or render, 2 a bad argument
// (also an OUT_DIR that cannot be written, checked before any work).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/command_line.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/output_files.hpp"
#include "kdpack_tools/parallel.hpp"
#include "kdpack_tools/png.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/workloads.hpp"

namespace {

using namespace kdpack;

/// Views are for the eye: 4096² is 16.8 million rays, about 0.9 GB of rays and hits.
constexpr int kMaxSize = 4096;

struct ViewsOptions {
    std::filesystem::path out;
    int size = 256;
    std::optional<std::filesystem::path> scene;
    std::optional<tools::View> camera;
};

/// Parses argv; nullopt after printing --help. Throws std::invalid_argument for the user.
std::optional<ViewsOptions> parse_options(int argc, char** argv) {
    cxxopts::Options spec("kdpack-views",
                          "Renders the camera table's view of every shared scene and the "
                          "built-in one (or of one mesh) as grey PNGs, to check them by eye.");
    // clang-format off
    spec.add_options()
        ("out", "folder for the PNGs (created if missing)", cxxopts::value<std::string>())
        ("size", "image width and height, in [1, " + std::to_string(kMaxSize) + "]",
         cxxopts::value<int>()->default_value("256"))
        ("scene", "render only this mesh file (.ply/.obj/.off/.gltf/.glb, optionally .gz)",
         cxxopts::value<std::string>())
        ("camera", "with --scene: 'ex,ey,ez,lx,ly,lz,fov' instead of the table's view",
         cxxopts::value<std::string>())
        ("h,help", "print this help");
    // clang-format on
    spec.parse_positional({"out", "size", "scene", "camera"});
    spec.positional_help("OUT_DIR [SIZE [MESH_FILE [CAMERA]]]").show_positional_help();
    const std::optional<cxxopts::ParseResult> parsed = tools::parse_command_line(spec, argc, argv);
    if (!parsed) return std::nullopt;
    const cxxopts::ParseResult& result = *parsed;
    if (result.count("out") == 0) throw std::invalid_argument("no OUT_DIR (--out) given");

    ViewsOptions options;
    options.out = result["out"].as<std::string>();
    options.size = result["size"].as<int>();
    if (options.size < 1 || options.size > kMaxSize)
        throw std::invalid_argument("--size must lie in [1, " + std::to_string(kMaxSize) +
                                    "], not " + std::to_string(options.size));
    if (result.count("scene") != 0) {
        options.scene = result["scene"].as<std::string>();
        if (options.scene->empty())
            throw std::invalid_argument("--scene: empty path (leave it out for every scene)");
    }
    if (result.count("camera") != 0) {
        if (!options.scene) throw std::invalid_argument("--camera needs --scene");
        try {
            options.camera = tools::parse_view(result["camera"].as<std::string>());
        } catch (const Error& e) {
            throw std::invalid_argument(e.what());
        }
    }
    tools::require_writable_folder(options.out, "--out");
    return options;
}

void render(const tools::Mesh& mesh, const std::filesystem::path& out, int size,
            const std::optional<tools::View>& override_view = std::nullopt) {
    const Scene scene(mesh.view());
    const tools::View view =
        override_view ? *override_view : tools::view_for(mesh.name, mesh.bounds());
    const tools::PinholeCamera camera(view, 1.0f);
    const auto pixels = static_cast<std::size_t>(size);
    std::vector<Ray> rays = camera.primary_rays(pixels, pixels);
    std::vector<Hit> hits(rays.size());
    tools::parallel_for_tiles(rays.size(), 1024, 2, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            Ray r = rays[i];
            scene.intersect(r, hits[i]);
        }
    });
    std::vector<float> t;
    for (const Hit& h : hits)
        if (h.valid()) t.push_back(h.t);
    std::sort(t.begin(), t.end());
    const float far = t.empty() ? 1.0f : t[t.size() * 98 / 100];
    std::vector<std::uint8_t> grey(rays.size(), 0);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!hits[i].valid()) continue;
        const Vec3 n = tools::unit_normal(mesh.view(), hits[i].prim);
        const float facing = std::fabs(dot(n, rays[i].direction));
        const float fog = 1.0f - 0.7f * std::min(hits[i].t / far, 1.0f);
        grey[i] = static_cast<std::uint8_t>(std::lround(40.0f + 215.0f * facing * fog));
    }
    const auto file = out / (mesh.name + ".png");
    tools::write_png(file, size, size, 1, grey);
    std::printf("%s: %s, %.1f %% of pixels hit -> %s\n", tools::describe(mesh).c_str(),
                tools::describe(view).c_str(), 100.0 * t.size() / rays.size(), file.c_str());
}

int run(const ViewsOptions& options) {
    if (options.scene) {
        render(tools::load_mesh(*options.scene), options.out, options.size, options.camera);
        return 0;
    }
    render(tools::default_scene(), options.out, options.size);
    for (const char* file :
         {"bunny.ply.gz", "sponza-dabrovic.ply.gz", "sibenik.ply.gz", "conference.ply.gz",
          "dragon.ply.gz", "teapot.ply.gz", "cornell_box.ply.gz"}) {
        if (const auto path = tools::shared_scene(file))
            render(tools::load_mesh(*path), options.out, options.size);
        else
            std::printf("%s: not found, skipped\n", file);
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const auto options = parse_options(argc, argv);
        return options ? run(*options) : 0;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "kdpack-views: %s (see --help)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-views: %s\n", e.what());
        return 1;
    }
}
