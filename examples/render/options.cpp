#include "options.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <cxxopts.hpp>

#include "kdpack/error.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/command_line.hpp"
#include "kdpack_tools/output_files.hpp"

namespace kdpack::render {

namespace {

BackendKind parse_backend(const std::string& name) {
    if (name == "kdpack") return BackendKind::kdpack;
    if (name == "embree") return BackendKind::embree;
    throw std::invalid_argument("--backend must be kdpack or embree, not '" + name + "'");
}

ImageKind parse_kind(const std::string& name) {
    if (name == "normals") return ImageKind::normals;
    if (name == "depth") return ImageKind::depth;
    if (name == "steps") return ImageKind::steps;
    throw std::invalid_argument("--debug must be normals, depth or steps, not '" + name + "'");
}

ShadingMode parse_mode(const std::string& name) {
    if (name == "path") return ShadingMode::path;
    if (name == "ao") return ShadingMode::ao;
    throw std::invalid_argument("--mode must be path or ao, not '" + name + "'");
}

// Parsed here rather than by cxxopts, whose message for a bad number does not name the option.
int parse_bounces(const std::string& text) {
    constexpr int kMaxBounces = 64;
    int value = -1;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || value < 0 ||
        value > kMaxBounces)
        throw std::invalid_argument("--bounces must be an integer in [0, " +
                                    std::to_string(kMaxBounces) + "], not '" + text + "'");
    return value;
}

float parse_exposure(const std::string& text) {
    float value = 0.0f;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !(value > 0.0f) ||
        !std::isfinite(value))
        throw std::invalid_argument("--exposure must be a positive number, not '" + text + "'");
    return value;
}

LightKind parse_light(const std::string& name) {
    if (name == "point") return LightKind::point;
    if (name == "eye") return LightKind::eye;
    throw std::invalid_argument("--light must be point or eye, not '" + name + "'");
}

int positive(const cxxopts::ParseResult& result, const char* name, int max) {
    const int value = result[name].as<int>();
    if (value < 1 || value > max)
        throw std::invalid_argument(std::string("--") + name + " must be in [1, " +
                                    std::to_string(max) + "], not " + std::to_string(value));
    return value;
}

} // namespace

std::optional<RenderOptions> parse_options(int argc, char** argv) {
    cxxopts::Options spec("kdpack-render",
                          "Renders a triangle scene with kdpack (or Embree) and writes a PNG: a "
                          "diffuse path tracer (or ambient occlusion) with one point light; "
                          "16-ray packets for primary rays, the stream API for the rest.");
    // clang-format off
    spec.add_options()
        ("scene", "mesh file (.ply/.obj/.off/.gltf/.glb, optionally .gz); repeat it for "
                  "several geometries (geom_id in the order given; a comma also separates "
                  "files); default: the built-in procedural scene",
                  cxxopts::value<std::vector<std::string>>())
        ("o,output", "PNG file to write", cxxopts::value<std::string>()->default_value("render.png"))
        ("width", "image width in pixels", cxxopts::value<int>()->default_value("512"))
        ("height", "image height in pixels", cxxopts::value<int>()->default_value("512"))
        ("camera", "override the scene's view from the camera table: 'ex,ey,ez,lx,ly,lz,fov' "
                   "(eye, look-at point, vertical field of view in degrees)", cxxopts::value<std::string>())
        ("threads", "tracing threads", cxxopts::value<int>()->default_value("2"))
        ("spp", "primary samples per pixel (jittered)", cxxopts::value<int>()->default_value("1"))
        ("mode", "path (diffuse path tracing: point light, sky, interreflections) or ao "
                 "(ambient occlusion plus the point light)",
                 cxxopts::value<std::string>()->default_value("path"))
        ("bounces", "diffuse bounces after the primary hit, each with a shadow ray to the "
                    "light (--mode path; 0: direct light only) [default: 2]",
                    cxxopts::value<std::string>())
        ("exposure", "brightness before tone mapping (--mode path) [default: 1]",
                     cxxopts::value<std::string>())
        ("ao-samples", "ambient-occlusion rays per primary hit (--mode ao) [default: 8]",
                       cxxopts::value<int>())
        ("light", "point (above and behind the camera for an object, under the top of the "
                  "scene for a view from inside; with shadow rays) or eye (at the camera, no "
                  "shadows)", cxxopts::value<std::string>()->default_value("point"))
        ("backend", "kdpack or embree (same rays)", cxxopts::value<std::string>()->default_value("kdpack"))
        ("diff", "render with both backends, write OUT-embree.png and OUT-diff.png and "
                 "print the number of differing pixels")
        ("debug", "debug view instead of shading: normals, depth, or steps (heat map of "
                  "kd-tree nodes visited per pixel)",
                  cxxopts::value<std::string>())
        ("no-progress", "never draw the progress bar")
        ("h,help", "print this help");
    // clang-format on
    spec.positional_help("");
    const std::optional<cxxopts::ParseResult> parsed = tools::parse_command_line(spec, argc, argv);
    if (!parsed) return std::nullopt;
    const cxxopts::ParseResult& result = *parsed;

    RenderOptions options;
    if (result.count("scene") != 0) {
        for (const std::string& file : result["scene"].as<std::vector<std::string>>()) {
            if (file.empty())
                throw std::invalid_argument("--scene: empty path (leave it out for the built-in "
                                            "scene)");
            options.scenes.emplace_back(file);
        }
        // cxxopts reads "--scene=" as no file at all rather than an empty one.
        if (options.scenes.empty())
            throw std::invalid_argument("--scene: empty path (leave it out for the built-in "
                                        "scene)");
    }
    options.output = result["output"].as<std::string>();
    options.width = positive(result, "width", 16384);
    options.height = positive(result, "height", 16384);
    if (result.count("camera") != 0) {
        options.camera = result["camera"].as<std::string>();
        try {
            tools::parse_view(options.camera); // reject a bad view before loading the scene
        } catch (const Error& e) {
            throw std::invalid_argument(e.what());
        }
    }
    options.threads = positive(result, "threads", 256);
    options.spp = positive(result, "spp", 1024);
    options.mode = parse_mode(result["mode"].as<std::string>());
    const bool path = options.mode == ShadingMode::path;
    if (result.count("bounces") != 0) {
        if (!path) throw std::invalid_argument("--bounces needs --mode path");
        options.bounces = parse_bounces(result["bounces"].as<std::string>());
    }
    if (result.count("exposure") != 0) {
        if (!path) throw std::invalid_argument("--exposure needs --mode path");
        options.exposure = parse_exposure(result["exposure"].as<std::string>());
    }
    if (result.count("ao-samples") != 0) {
        if (path) throw std::invalid_argument("--ao-samples needs --mode ao");
        options.ao_samples = positive(result, "ao-samples", 1024);
    }
    options.light = parse_light(result["light"].as<std::string>());
    options.backend = parse_backend(result["backend"].as<std::string>());
    options.diff = result.count("diff") != 0;
    if (result.count("debug") != 0) options.kind = parse_kind(result["debug"].as<std::string>());
    options.progress = result.count("no-progress") == 0;
    if (options.kind == ImageKind::steps && options.backend == BackendKind::embree)
        throw std::invalid_argument("--debug steps counts kdpack's kd-tree steps: use "
                                    "--backend kdpack");
    // Before the scene is loaded and rendered, not after.
    tools::require_writable_file(options.output, "--output");
    if (options.diff) {
        tools::require_writable_file(with_suffix(options.output, "-embree"), "--output");
        tools::require_writable_file(with_suffix(options.output, "-diff"), "--output");
    }
    return options;
}

std::filesystem::path with_suffix(const std::filesystem::path& path, const char* suffix) {
    std::filesystem::path out = path;
    out.replace_filename(path.stem().string() + suffix + path.extension().string());
    return out;
}

} // namespace kdpack::render
