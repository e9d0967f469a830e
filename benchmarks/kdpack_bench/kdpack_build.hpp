// Builds kdpack's scene with 1 and 2 build threads (both timed and reported) and keeps the
// one whose thread count matches the tracing threads; the trees are identical either way.
// As for Embree, one untimed warm-up build comes first (the first build of a process pays
// for first-touch page faults), then the median of `reps` builds per thread count.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack_tools/progress.hpp"
#include "report.hpp"

namespace kdpack::bench {

struct KdpackEngine {
    std::unique_ptr<Scene> scene;
    /// The same mesh in the watertight mode (SceneOptions::watertight), for the
    /// *-watertight modes; built once, untimed, with the tracing threads.
    std::unique_ptr<Scene> watertight;
    std::vector<BuildTiming> builds; ///< "threads=1", "threads=2"
    std::size_t traced = 0;          ///< index in `builds` of `scene`'s build
};

/// kdpack builds of `geometries` (geom_id = index) with 1 and 2 threads; `trace_threads`
/// selects the one kept.
KdpackEngine build_kdpack(std::span<const SceneGeometry> geometries, int trace_threads, int reps,
                          const tools::Progress& progress);

} // namespace kdpack::bench
