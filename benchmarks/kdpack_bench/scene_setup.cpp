#include "scene_setup.hpp"

#include "kdpack_tools/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace kdpack::bench {

namespace {

/// "conference" from ".../conference.ply.gz".
std::string file_stem(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    return name.substr(0, name.find('.'));
}

/// "1e+06" for 1e6, "250" for 250: short enough for the scene column.
std::string short_number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

/// Appends two triangles: a square of half-size `half` centred under `bounds` in the plane
/// normal to the view's dominant up axis, a thousandth of the bounds' extent below them so
/// that it is never coplanar with the scene's own floor.
void add_floor(tools::Mesh& mesh, const Box3& bounds, Vec3 up, double half) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (std::fabs(up[a]) > std::fabs(up[axis])) axis = a;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const Vec3 extent = bounds.diagonal();
    const double gap = 1e-3 * std::max({double(extent.x), double(extent.y), double(extent.z)});
    const double level =
        up[axis] > 0.0f ? double(bounds.lo[axis]) - gap : double(bounds.hi[axis]) + gap;
    const auto corner = [&](double su, double sv) {
        double p[3];
        p[axis] = level;
        p[u] = 0.5 * (double(bounds.lo[u]) + double(bounds.hi[u])) + su * half;
        p[v] = 0.5 * (double(bounds.lo[v]) + double(bounds.hi[v])) + sv * half;
        const auto first = static_cast<std::uint32_t>(mesh.positions.size() / 3);
        for (double c : p)
            mesh.positions.push_back(static_cast<float>(c));
        return first;
    };
    const std::uint32_t a = corner(-1, -1), b = corner(1, -1), c = corner(1, 1), d = corner(-1, 1);
    mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
}

} // namespace

std::vector<SceneGeometry> BenchScene::geometries() const {
    std::vector<SceneGeometry> list;
    for (const tools::Mesh& mesh : meshes)
        list.push_back({mesh.view()});
    return list;
}

std::size_t BenchScene::triangle_count() const {
    std::size_t count = 0;
    for (const tools::Mesh& mesh : meshes)
        count += mesh.triangle_count();
    return count;
}

BenchScene setup_scene(const Options& options, const tools::Progress& progress) {
    BenchScene scene;
    // A malformed --camera is reported before the (possibly slow) scene load.
    const std::optional<tools::View> override_view =
        options.camera ? std::optional(tools::parse_view(*options.camera)) : std::nullopt;
    if (options.scenes.empty()) {
        progress.step("scene: generating the built-in procedural scene");
        scene.meshes.push_back(tools::default_scene());
        scene.paths.emplace_back();
        scene.name = scene.meshes.back().name;
    }
    for (const std::string& path : options.scenes) {
        progress.step("scene: loading " + path);
        scene.meshes.push_back(tools::load_mesh(path));
        scene.paths.push_back(path);
        if (!scene.name.empty()) scene.name += '+';
        scene.name += file_stem(path);
    }
    for (std::size_t g = 0; g < scene.meshes.size(); ++g) {
        const std::string which =
            scene.meshes.size() > 1 ? "geom_id " + std::to_string(g) + ": " : "";
        progress.step("scene: " + which + tools::describe(scene.meshes[g]));
        scene.bounds.extend(scene.meshes[g].bounds());
    }
    const Vec3 d = scene.bounds.diagonal();
    scene.diagonal = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
    scene.view = override_view ? *override_view : tools::view_for(scene.name, scene.bounds);
    scene.view_text = tools::describe(scene.view);
    if (options.floor > 0.0) {
        add_floor(scene.meshes.back(), scene.bounds, scene.view.up, options.floor);
        scene.name += "+floor" + short_number(options.floor);
        progress.step("scene: added a floor of half-size " + short_number(options.floor));
    }
    return scene;
}

} // namespace kdpack::bench
