#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <cxxopts.hpp>

#include "kdpack_tools/command_line.hpp"
#include "kdpack_tools/output_files.hpp"

namespace kdpack::bench {

namespace {

void require(bool condition, const std::string& message) {
    if (!condition) throw std::invalid_argument(message);
}

} // namespace

std::optional<Options> parse_options(int argc, char** argv) {
    Options o;
    cxxopts::Options cli("kdpack-bench",
                         "Ray throughput of kdpack against Embree 3 on the same rays, after "
                         "checking that both engines agree ray for ray.");
    // clang-format off
    cli.add_options()
        ("scene", "mesh file (.ply/.obj/... optionally .gz); repeat it for several geometries "
                  "(geom_id in the order given; a comma also separates files); default: the "
                  "built-in procedural scene",
         cxxopts::value<std::vector<std::string>>())
        ("workload", "comma-separated subset of primary,shadow,ao,diffuse (default: all)",
         cxxopts::value<std::vector<std::string>>())
        ("camera", "eye, look-at point and vertical fov in degrees: ex,ey,ez,lx,ly,lz,fov "
                   "(default: the scene's entry in the tools layer's view table)",
         cxxopts::value<std::string>())
        ("floor", "add a square floor of this half-size under the scene (2 triangles, just below "
                  "its bounds); the view, light and AO length stay the scene's own",
         cxxopts::value(o.floor))
        ("width", "image width of the primary rays", cxxopts::value(o.width))
        ("height", "image height of the primary rays", cxxopts::value(o.height))
        ("threads", "tracing threads, 1 or 2 (also kdpack's build threads)",
         cxxopts::value(o.threads))
        ("reps", "timed repetitions per mode (>= 5 for published numbers)",
         cxxopts::value(o.reps))
        ("build-reps", "timed Embree builds per configuration, after one warm-up",
         cxxopts::value(o.build_reps))
        ("tile", "rays per scheduling tile and per stream call (multiple of 16)",
         cxxopts::value(o.tile))
        ("json", "write the JSON report to this file", cxxopts::value(o.json))
        ("png", "render the primary view (depth and normal shading) to this PNG",
         cxxopts::value(o.png))
        ("q,quiet", "no progress lines on stderr", cxxopts::value(o.quiet))
        ("h,help", "print this help");
    // clang-format on
    const std::optional<cxxopts::ParseResult> result = tools::parse_command_line(cli, argc, argv);
    if (!result) return std::nullopt;
    const cxxopts::ParseResult& parsed = *result;
    if (parsed.count("workload") != 0) {
        for (const std::string& name : parsed["workload"].as<std::vector<std::string>>()) {
            const auto& known = all_workloads();
            require(std::find(known.begin(), known.end(), name) != known.end(),
                    "--workload: unknown workload '" + name +
                        "' (expected primary, shadow, ao or diffuse)");
            if (std::find(o.workloads.begin(), o.workloads.end(), name) == o.workloads.end())
                o.workloads.push_back(name);
        }
        // Secondary workloads start at the primary hits, so run order follows all_workloads().
        std::vector<std::string> ordered;
        for (const std::string& name : all_workloads())
            if (std::find(o.workloads.begin(), o.workloads.end(), name) != o.workloads.end())
                ordered.push_back(name);
        o.workloads = ordered;
    } else {
        o.workloads = all_workloads();
    }
    if (parsed.count("scene") != 0) {
        o.scenes = parsed["scene"].as<std::vector<std::string>>();
        // cxxopts reads "--scene=" as no file at all rather than an empty one.
        require(!o.scenes.empty() && std::none_of(o.scenes.begin(), o.scenes.end(),
                                                  [](const std::string& s) { return s.empty(); }),
                "--scene: empty path (leave it out for the built-in scene)");
    }
    if (parsed.count("camera") != 0) o.camera = parsed["camera"].as<std::string>();
    require(std::isfinite(o.floor) && o.floor >= 0.0 && o.floor <= 1e30,
            "--floor must be a half-size in [0, 1e30]");
    require(o.width >= 1 && o.width <= 16384, "--width must lie in [1, 16384]");
    require(o.height >= 1 && o.height <= 16384, "--height must lie in [1, 16384]");
    require(o.threads == 1 || o.threads == 2, "--threads must be 1 or 2");
    require(o.reps >= 1 && o.reps <= 1000, "--reps must lie in [1, 1000]");
    require(o.build_reps >= 1 && o.build_reps <= 100, "--build-reps must lie in [1, 100]");
    require(o.tile >= 16 && o.tile <= 65536 && o.tile % 16 == 0,
            "--tile must be a multiple of 16 in [16, 65536]");
    // Before the run, not after its minutes of work.
    if (parsed.count("json") != 0) tools::require_writable_file(o.json, "--json");
    if (parsed.count("png") != 0) tools::require_writable_file(o.png, "--png");
    return o;
}

} // namespace kdpack::bench
