// One engine/mode pair of the benchmark ("kdpack packet16", "embree rtcIntersect1M", ...) and
// the runner that traces a whole ray buffer with it on the shared tile scheduler.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <utility>

#include "agreement.hpp"
#include "kdpack/ray.hpp"

namespace kdpack::bench {

/// Traces rays[begin, end) and writes their answers into the same range of the results.
using TileTrace =
    std::function<void(std::span<const Ray>, TraceResults&, std::size_t, std::size_t)>;

struct TraceMode {
    TraceMode(std::string engine_name, std::string mode_name, TileTrace trace)
        : engine(std::move(engine_name)), mode(std::move(mode_name)), trace_tile(std::move(trace)) {
    }

    std::string engine; ///< "kdpack" or "embree"
    std::string mode;   ///< "single", "packet8", "rtcIntersect16", "packet16-kernel", ...
    TileTrace trace_tile;
    /// When set, what the timed runs call instead of trace_tile: the same engine calls on the
    /// same inputs without reading the answers back (the kernel timings, trace_loops.hpp).
    TileTrace timed_tile;
    /// A "-kernel" mode: its packets are prepared before the runs, the timed runs are the
    /// packet copies and the engine calls (else the whole call: gathering rays, the engine
    /// call, writing answers back).
    bool kernel = false;
};

/// Which of a mode's tile loops a run uses.
enum class RunKind {
    validated, ///< trace_tile: every answer written to `out`
    timed,     ///< timed_tile when the mode has one, else trace_tile
};

/// Traces every ray of `rays` into `out` (sized like `rays`) with `threads` threads over tiles
/// of `tile` rays (the scheduler both engines share); FTZ/DAZ is set in every tracing thread.
void run_mode(const TraceMode& mode, std::span<const Ray> rays, TraceResults& out, int threads,
              std::size_t tile, RunKind kind = RunKind::validated);

} // namespace kdpack::bench
