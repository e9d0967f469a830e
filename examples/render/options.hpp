// Command line of kdpack-render.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace kdpack::render {

/// Which tracer renders the image.
enum class BackendKind { kdpack, embree };

/// What the image shows: the shaded render, or one of the debug views.
enum class ImageKind { shaded, normals, depth, steps };

/// Where the point light sits: at a fixed spot of the scene (with shadows), or at the eye.
enum class LightKind { point, eye };

struct RenderOptions {
    std::filesystem::path scene; ///< empty: the built-in procedural scene
    std::filesystem::path output = "render.png";
    int width = 512;
    int height = 512;
    std::string camera; ///< empty: the scene's view from the camera table
    int threads = 2;
    int spp = 1;        ///< primary samples per pixel (jittered)
    int ao_samples = 8; ///< ambient-occlusion rays per primary hit
    BackendKind backend = BackendKind::kdpack;
    bool diff = false; ///< render with both backends and compare
    ImageKind kind = ImageKind::shaded;
    LightKind light = LightKind::point;
    bool progress = true;
};

/// Parses argv. Returns nullopt after printing --help; throws std::invalid_argument with a
/// message for the user on a bad option, an empty --scene, or an output that cannot be
/// written (with --diff, also the two files named after it).
std::optional<RenderOptions> parse_options(int argc, char** argv);

/// `path` with `suffix` before its extension: the --diff outputs ("out-embree.png").
std::filesystem::path with_suffix(const std::filesystem::path& path, const char* suffix);

} // namespace kdpack::render
