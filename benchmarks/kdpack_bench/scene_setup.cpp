#include "scene_setup.hpp"

#include "kdpack_tools/procedural.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

namespace kdpack::bench {

namespace {

/// "conference" from ".../conference.ply.gz".
std::string file_stem(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    return name.substr(0, name.find('.'));
}

} // namespace

BenchScene setup_scene(const Options& options, const tools::Progress& progress) {
    BenchScene scene;
    // A malformed --camera is reported before the (possibly slow) scene load.
    const std::optional<tools::View> override_view =
        options.camera ? std::optional(tools::parse_view(*options.camera)) : std::nullopt;
    if (options.scene.empty()) {
        progress.step("scene: generating the built-in procedural scene");
        scene.mesh = tools::default_scene();
        scene.name = scene.mesh.name;
    } else {
        progress.step("scene: loading " + options.scene);
        scene.mesh = tools::load_mesh(options.scene);
        scene.name = file_stem(options.scene);
    }
    progress.step("scene: " + tools::describe(scene.mesh));
    scene.bounds = scene.mesh.bounds();
    const Vec3 d = scene.bounds.diagonal();
    scene.diagonal = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
    scene.view = override_view ? *override_view : tools::view_for(scene.name, scene.bounds);
    scene.view_text = tools::describe(scene.view);
    return scene;
}

} // namespace kdpack::bench
