// Peak heap use of a stretch of code, for kdpack's build memory next to Embree's (whose own
// memory monitor callback reports its peak). The driver replaces the global operator new and
// delete (every form) with versions that count, inside peak_heap_growth only, the usable sizes
// of the blocks allocated and freed, summed over all threads, so a build's peak includes its
// TBB workers' allocations. Blocks from malloc itself (TBB's internals, Embree's aligned allocator)
// are not counted.
#pragma once

#include <cstddef>

namespace kdpack::bench {

/// Starts counting: from now on, bytes allocated minus bytes freed, and their peak.
void start_heap_count();

/// Stops counting and returns the peak of the allocated-minus-freed bytes since the start.
std::size_t stop_heap_count();

/// How far above its starting point the heap grew while `work` ran. Counting costs an atomic
/// update per allocation on every thread, so time nothing inside it.
template <class Work>
std::size_t peak_heap_growth(Work&& work) {
    start_heap_count();
    try {
        work();
    } catch (...) {
        stop_heap_count();
        throw;
    }
    return stop_heap_count();
}

} // namespace kdpack::bench
