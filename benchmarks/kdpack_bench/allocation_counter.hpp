// Peak heap use of a stretch of code, for kdpack's build memory next to Embree's (whose own
// memory monitor callback reports its peak). The driver replaces the global operator new and
// delete (every form) with counting versions: live bytes are the usable sizes of the blocks
// still allocated, summed over all threads, so a build's peak includes its TBB workers'
// allocations. Blocks from malloc itself (TBB's internals, Embree's aligned allocator) are
// not counted.
#pragma once

#include <cstddef>

namespace kdpack::bench {

/// Heap bytes allocated through operator new and not yet freed.
std::size_t live_heap_bytes();

/// The largest live_heap_bytes() since the last reset_heap_peak() (or the start).
std::size_t heap_peak_bytes();

/// Starts a new peak at the current live bytes.
void reset_heap_peak();

/// How far above its starting point the heap grew while `work` ran.
template <class Work>
std::size_t peak_heap_growth(Work&& work) {
    reset_heap_peak();
    const std::size_t before = live_heap_bytes();
    work();
    return heap_peak_bytes() - before;
}

} // namespace kdpack::bench
