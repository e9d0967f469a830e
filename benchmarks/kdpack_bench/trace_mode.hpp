// One engine/mode pair of the benchmark ("kdpack packet16", "embree rtcIntersect1M", ...) and
// the runner that traces a whole ray buffer with it on the shared tile scheduler.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>

#include "agreement.hpp"
#include "kdpack/ray.hpp"

namespace kdpack::bench {

/// Traces rays[begin, end) and writes their answers into the same range of the results.
using TileTrace =
    std::function<void(std::span<const Ray>, TraceResults&, std::size_t, std::size_t)>;

struct TraceMode {
    std::string engine; ///< "kdpack" or "embree"
    std::string mode;   ///< "single", "packet8", "rtcIntersect16", ...
    TileTrace trace_tile;
};

/// Traces every ray of `rays` into `out` (sized like `rays`) with `threads` threads over tiles
/// of `tile` rays (the scheduler both engines share); FTZ/DAZ is set in every tracing thread.
void run_mode(const TraceMode& mode, std::span<const Ray> rays, TraceResults& out, int threads,
              std::size_t tile);

} // namespace kdpack::bench
