// Command line of kdpack-bench: what to trace, how often, and where the results go.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace kdpack::bench {

/// Everything the command line can set. Defaults give the run `make bench` does: the
/// built-in procedural scene, all workloads, 1024x1024 primary rays, 2 threads, 5 repetitions.
struct Options {
    /// Mesh files, one geometry each (geom_id in this order); empty = the built-in scene.
    std::vector<std::string> scenes;
    std::vector<std::string> workloads; ///< subset of primary, shadow, ao, diffuse (in order)
    std::optional<std::string> camera;  ///< "ex,ey,ez,lx,ly,lz,fov" overriding the view table
    /// Half-size of a square ground plane added under the scene (0 = none): a model on a huge
    /// floor, the view and the secondary rays' lengths those of the model alone.
    double floor = 0.0;
    int width = 1024;
    int height = 1024;
    int threads = 2;    ///< tracing and kdpack build threads: 1 or 2
    int reps = 5;       ///< timed repetitions per mode (after one warm-up run)
    int build_reps = 3; ///< timed Embree builds per configuration (after one warm-up build)
    int tile = 256;     ///< rays per scheduling tile (and per stream call)
    std::string json;   ///< write the JSON report here when not empty
    std::string png;    ///< render the primary view here when not empty
    bool quiet = false; ///< no progress lines on stderr
};

/// The workloads in the order they are run.
inline const std::vector<std::string>& all_workloads() {
    static const std::vector<std::string> names = {"primary", "shadow", "ao", "diffuse"};
    return names;
}

/// Parses argv. Returns nullopt after printing the help text (--help). Throws
/// std::invalid_argument with a message naming the option for anything out of range, an
/// empty --scene (or an empty one of several), or a --json or --png file that cannot be written.
std::optional<Options> parse_options(int argc, char** argv);

} // namespace kdpack::bench
