// kdpack-bench's heap counter: the peak of a stretch of code is its largest live allocation
// above the starting point, whichever form of operator new made it and whichever thread.
// Nothing is counted outside it.
#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"
#include "kdpack/aligned_vector.hpp"

namespace kdpack::bench {
namespace {

constexpr std::size_t kMiB = std::size_t(1) << 20;

TEST(AllocationCounter, PeakIsTheLargestLiveAllocationAboveTheStart) {
    const std::size_t peak = peak_heap_growth([] {
        std::vector<char> first(4 * kMiB);
        first[0] = 1;
        std::vector<char> second(2 * kMiB); // both live: 6 MiB
        second[0] = 1;
    });
    EXPECT_GE(peak, 6 * kMiB);
    EXPECT_LT(peak, 6 * kMiB + 64 * 1024);
}

TEST(AllocationCounter, CountsAlignedArraysAndOtherThreads) {
    const std::size_t peak = peak_heap_growth([] {
        AlignedVector<float> aligned(kMiB); // 4 MiB through the aligned operator new
        aligned[0] = 1.0f;
        std::unique_ptr<char[]> from_worker; // escapes the thread, so it cannot be elided
        std::thread worker([&] { from_worker = std::make_unique<char[]>(3 * kMiB); });
        worker.join();
    });
    EXPECT_GE(peak, 4 * kMiB + 3 * kMiB);
    EXPECT_LT(peak, 7 * kMiB + 256 * 1024);
}

TEST(AllocationCounter, FreedBlocksDoNotCountTowardsALaterPeak) {
    {
        std::vector<char> big(8 * kMiB);
        big[0] = 1;
    }
    const std::size_t peak = peak_heap_growth([] {
        std::vector<char> small(kMiB);
        small[0] = 1;
    });
    EXPECT_GE(peak, kMiB);
    EXPECT_LT(peak, 2 * kMiB);
}

// A block from before the window freed inside it lowers the heap: the growth is what the
// window added on top of where it started, never more.
TEST(AllocationCounter, FreeingAnOlderBlockLowersTheGrowth) {
    auto old = std::make_unique<std::vector<char>>(4 * kMiB);
    (*old)[0] = 1;
    const std::size_t peak = peak_heap_growth([&] {
        old.reset();
        std::vector<char> smaller(2 * kMiB); // the heap is 2 MiB below where it started
        smaller[0] = 1;
    });
    EXPECT_EQ(peak, 0u);
}

} // namespace
} // namespace kdpack::bench
