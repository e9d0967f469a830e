// How many threads a TBB arena can have: shared by the parallel build and the tools'
// parallel_for_tiles (kdpack_tools/parallel.hpp), so neither asks TBB for more than it allows.
#pragma once

#include <tbb/global_control.h>

#include <algorithm>
#include <cstddef>

namespace kdpack::detail {

/// `threads` capped at the parallelism TBB allows this process: the value of
/// tbb::global_control::max_allowed_parallelism, which is the hardware threads (of the
/// process's affinity mask) unless the application sets a global_control. A larger arena
/// gets no more threads, and TBB prints a warning on stderr for it; kdpack never prints.
inline int arena_threads(int threads) {
    const std::size_t allowed =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), allowed));
}

} // namespace kdpack::detail
