#include "trace_mode.hpp"

#include "interim_support.hpp"

namespace kdpack::bench {

void run_mode(const TraceMode& mode, std::span<const Ray> rays, TraceResults& out, int threads,
              std::size_t tile) {
    interim::parallel_for_tiles(
        rays.size(), tile, threads, [&](std::size_t begin, std::size_t end) {
            interim::enable_ftz_daz(); // per tile: cheap, and covers every thread the pool uses
            mode.trace_tile(rays, out, begin, end);
        });
}

} // namespace kdpack::bench
