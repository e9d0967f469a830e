#include "trace_mode.hpp"

#include "kdpack_tools/fp_mode.hpp"
#include "kdpack_tools/parallel.hpp"

namespace kdpack::bench {

void run_mode(const TraceMode& mode, std::span<const Ray> rays, TraceResults& out, int threads,
              std::size_t tile, RunKind kind) {
    const TileTrace& trace =
        kind == RunKind::timed && mode.timed_tile ? mode.timed_tile : mode.trace_tile;
    tools::parallel_for_tiles(rays.size(), tile, threads, [&](std::size_t begin, std::size_t end) {
        tools::enable_ftz_daz(); // per tile: cheap, and covers whichever thread runs it
        trace(rays, out, begin, end);
    });
}

} // namespace kdpack::bench
