#include "scene_setup.hpp"

#include "kdpack_tools/procedural.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace kdpack::bench {

namespace {

/// "ex,ey,ez,lx,ly,lz[,fov]".
interim::View parse_camera(const std::string& text) {
    std::vector<float> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            std::size_t used = 0;
            values.push_back(std::stof(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            throw std::invalid_argument("--camera: '" + item + "' is not a number");
        }
    }
    if (values.size() != 6 && values.size() != 7)
        throw std::invalid_argument("--camera expects ex,ey,ez,lx,ly,lz[,fov], got '" + text + "'");
    interim::View view{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}};
    if (values.size() == 7) view.vfov_deg = values[6];
    if (!(view.vfov_deg > 0.0f && view.vfov_deg < 180.0f))
        throw std::invalid_argument("--camera: the field of view must lie in (0, 180) degrees");
    if (!(length_squared(view.target - view.eye) > 0.0f))
        throw std::invalid_argument("--camera: eye and look-at point coincide");
    return view;
}

std::string describe(const interim::View& v) {
    char text[160];
    std::snprintf(text, sizeof text, "eye (%g, %g, %g) -> look-at (%g, %g, %g), fov %g", v.eye.x,
                  v.eye.y, v.eye.z, v.target.x, v.target.y, v.target.z, v.vfov_deg);
    return text;
}

/// "conference" from ".../conference.ply.gz".
std::string file_stem(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    return name.substr(0, name.find('.'));
}

} // namespace

BenchScene setup_scene(const Options& options, const Progress& progress) {
    BenchScene scene;
    // A malformed --camera is reported before the (possibly slow) scene load.
    interim::View view = options.camera ? parse_camera(*options.camera) : interim::View{};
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
    if (!options.camera) view = interim::view_for(scene.name, scene.bounds);
    scene.camera = interim::Camera::look_at(view.eye, view.target, view.vfov_deg);
    scene.view_text = describe(view);
    return scene;
}

} // namespace kdpack::bench
