// Command line of kdpack-render.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace kdpack::render {

/// Which tracer renders the image.
enum class BackendKind { kdpack, embree };

/// What the image shows: the shaded render, or one of the debug views.
enum class ImageKind { shaded, normals, depth, steps };

/// How the shaded render lights a surface: a diffuse path tracer (point light with next-event
/// estimation, a uniform sky, interreflections), or ambient occlusion plus the point light.
enum class ShadingMode { path, ao };

/// Where the point light sits: the scene's light (with shadows: lighting.hpp), or at the eye.
enum class LightKind { point, eye };

struct RenderOptions {
    /// The scene's geometries, geom_id in this order; empty: the built-in procedural scene.
    std::vector<std::filesystem::path> scenes;
    std::filesystem::path output = "render.png";
    int width = 512;
    int height = 512;
    std::string camera; ///< empty: the scene's view from the camera table
    int threads = 2;
    int spp = 1; ///< primary samples per pixel (jittered)
    ShadingMode mode = ShadingMode::path;
    int bounces = 2;       ///< diffuse bounces after the primary hit (mode path)
    float exposure = 1.0f; ///< scale of the linear radiance before tone mapping (mode path)
    int ao_samples = 8;    ///< ambient-occlusion rays per primary hit (mode ao)
    BackendKind backend = BackendKind::kdpack;
    bool diff = false; ///< render with both backends and compare
    ImageKind kind = ImageKind::shaded;
    LightKind light = LightKind::point;
    bool progress = true;
};

/// Parses argv. Returns nullopt after printing --help; throws std::invalid_argument with a
/// message for the user on a bad option, an empty --scene, an option of the other shading mode
/// (--bounces with --mode ao, --ao-samples with --mode path), or an output that cannot be
/// written (with --diff, also the two files named after it).
std::optional<RenderOptions> parse_options(int argc, char** argv);

/// `path` with `suffix` before its extension: the --diff outputs ("out-embree.png").
std::filesystem::path with_suffix(const std::filesystem::path& path, const char* suffix);

} // namespace kdpack::render
