// kdpack-views: renders every table view (camera.hpp) of the shared scenes and the default
// scene as a small grey PNG (facing ratio |n . d|, darkened with distance), so that the views
// can be checked by eye. Uses kdpack's own Scene for the primary rays.
//   kdpack-views OUT_DIR [SIZE [MESH_FILE [CAMERA]]]
// SIZE: image width and height (default 256). With MESH_FILE only that mesh is rendered, from
// its table view or from CAMERA ("ex,ey,ez,lx,ly,lz,fov", as --camera of kdpack-bench).
#include <stb/stb_image_write.h> // the implementation is in libstb (Debian's libstb-dev)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/parallel.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/workloads.hpp"

namespace {

using namespace kdpack;

void render(const tools::Mesh& mesh, const std::filesystem::path& out, std::size_t size,
            const std::optional<tools::View>& override_view = std::nullopt) {
    const Scene scene(mesh.view());
    const tools::View view =
        override_view ? *override_view : tools::view_for(mesh.name, mesh.bounds());
    const tools::PinholeCamera camera(view, 1.0f);
    std::vector<Ray> rays = camera.primary_rays(size, size);
    std::vector<Hit> hits(rays.size());
    parallel_for_tiles(rays.size(), 1024, 2, [&](std::size_t b, std::size_t e) {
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
    std::vector<unsigned char> grey(rays.size(), 0);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!hits[i].valid()) continue;
        const Vec3 n = tools::unit_normal(mesh.view(), hits[i].prim);
        const float facing = std::fabs(dot(n, rays[i].direction));
        const float fog = 1.0f - 0.7f * std::min(hits[i].t / far, 1.0f);
        grey[i] = static_cast<unsigned char>(std::lround(40.0f + 215.0f * facing * fog));
    }
    const auto file = out / (mesh.name + ".png");
    stbi_write_png(file.c_str(), static_cast<int>(size), static_cast<int>(size), 1, grey.data(),
                   static_cast<int>(size));
    std::printf("%s: %s, %.1f %% of pixels hit -> %s\n", tools::describe(mesh).c_str(),
                tools::describe(view).c_str(), 100.0 * t.size() / rays.size(), file.c_str());
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: kdpack-views OUT_DIR [SIZE [MESH_FILE [CAMERA]]]\n");
        return 2;
    }
    const std::filesystem::path out = argv[1];
    const std::size_t size = argc > 2 ? std::stoul(argv[2]) : 256;
    std::filesystem::create_directories(out);
    try {
        if (argc > 3) {
            const auto view = argc > 4 ? std::optional(tools::parse_view(argv[4])) : std::nullopt;
            render(tools::load_mesh(argv[3]), out, size, view);
            return 0;
        }
        render(tools::default_scene(), out, size);
        for (const char* file :
             {"bunny.ply.gz", "sponza-dabrovic.ply.gz", "sibenik.ply.gz", "conference.ply.gz",
              "dragon.ply.gz", "teapot.ply.gz", "cornell_box.ply.gz"}) {
            if (const auto path = tools::shared_scene(file))
                render(tools::load_mesh(*path), out, size);
            else
                std::printf("%s: not found, skipped\n", file);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-views: %s\n", e.what());
        return 1;
    }
    return 0;
}
