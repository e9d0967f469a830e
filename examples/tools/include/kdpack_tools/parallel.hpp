// parallel_for_tiles: the one way kdpack's tools split work over threads, so that kdpack and
// Embree are scheduled identically in benchmarks (same tiles, same thread count, same
// scheduler) and differences in throughput come from the engines, not the loop around them.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

#include "arena_threads.hpp"
#include "kdpack/error.hpp"

namespace kdpack::tools {

using kdpack::detail::arena_threads;

/// Calls body(begin, end) for the tiles [0, tile), [tile, 2 tile), ... covering [0, count)
/// (the last one may be shorter), each exactly once.
///
/// Contract:
/// - threads == 1: the tiles run inline on the calling thread, in increasing order.
/// - threads > 1: the tiles run in a fresh tbb::task_arena of arena_threads(threads) threads
///   (the caller takes part) with tbb::simple_partitioner over tile indices, so every task is
///   exactly one tile and idle threads steal whole tiles; the tiling never depends on the
///   engine or on timing, only which thread runs which tile does. Tiles may run concurrently
///   and in any order: the body must only write what its range owns. Creating the arena
///   costs tens of microseconds; call this once per batch of work, not per tile.
/// - Per-thread state (MXCSR for FTZ/DAZ, scratch buffers) is the body's business: it may
///   call tbb::this_task_arena::current_thread_index() to pick a per-thread slot.
/// - An exception thrown by the body cancels the remaining tiles and is rethrown here.
/// Throws kdpack::Error (invalid_argument) when tile == 0 or threads < 1.
template <class Body>
void parallel_for_tiles(std::size_t count, std::size_t tile, int threads, Body&& body) {
    if (tile == 0) throw Error(ErrorCode::invalid_argument, "parallel_for_tiles: tile size 0");
    if (threads < 1) throw Error(ErrorCode::invalid_argument, "parallel_for_tiles: threads < 1");
    const std::size_t tiles = count / tile + (count % tile != 0 ? 1 : 0);
    auto run_tile = [&](std::size_t t) {
        const std::size_t begin = t * tile;
        body(begin, std::min(begin + tile, count));
    };
    if (threads == 1) {
        for (std::size_t t = 0; t < tiles; ++t)
            run_tile(t);
        return;
    }
    tbb::task_arena arena(arena_threads(threads));
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, tiles, 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t t = r.begin(); t != r.end(); ++t)
                    run_tile(t);
            },
            tbb::simple_partitioner{});
    });
}

} // namespace kdpack::tools
