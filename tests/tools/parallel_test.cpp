// parallel_for_tiles: every index covered exactly once by the promised tiles, inline order for
// one thread, both threads used for two, exceptions propagated, bad arguments rejected.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack_tools/parallel.hpp"

namespace kdpack::tools {
namespace {

TEST(ParallelForTiles, CoversEveryIndexOnceWithTheGivenTiles) {
    for (const int threads : {1, 2}) {
        for (const std::size_t count : {0u, 1u, 63u, 64u, 65u, 10000u}) {
            for (const std::size_t tile : {1u, 7u, 64u, 100000u}) {
                std::vector<std::atomic<int>> seen(count);
                std::mutex m;
                std::set<std::pair<std::size_t, std::size_t>> ranges;
                parallel_for_tiles(count, tile, threads, [&](std::size_t b, std::size_t e) {
                    for (std::size_t i = b; i < e; ++i)
                        ++seen[i];
                    std::lock_guard lock(m);
                    ranges.insert({b, e});
                });
                for (std::size_t i = 0; i < count; ++i)
                    ASSERT_EQ(seen[i].load(), 1) << i;
                std::set<std::pair<std::size_t, std::size_t>> expected;
                for (std::size_t b = 0; b < count; b += tile)
                    expected.insert({b, std::min(b + tile, count)});
                EXPECT_EQ(ranges, expected) << count << " / " << tile << " / " << threads;
            }
        }
    }
}

TEST(ParallelForTiles, OneThreadRunsInlineInOrder) {
    const auto caller = std::this_thread::get_id();
    std::vector<std::size_t> begins;
    parallel_for_tiles(100, 10, 1, [&](std::size_t b, std::size_t) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        begins.push_back(b);
    });
    EXPECT_EQ(begins, (std::vector<std::size_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90}));
}

TEST(ParallelForTiles, TwoThreadsRunInAnArenaOfArenaThreads) {
    std::atomic<int> max_concurrency{0};
    parallel_for_tiles(64, 1, 2, [&](std::size_t, std::size_t) {
        int seen = max_concurrency.load();
        const int now = tbb::this_task_arena::max_concurrency();
        while (now > seen && !max_concurrency.compare_exchange_weak(seen, now)) {
        }
    });
    EXPECT_EQ(max_concurrency.load(), arena_threads(2)); // 2 with two hardware threads
}

TEST(ParallelForTiles, MoreThreadsThanTbbAllowsRunSilentlyInTheAllowedArena) {
    parallel_for_tiles(64, 1, 2, [](std::size_t, std::size_t) {}); // TBB's worker limit is set
    const int allowed = arena_threads(1000);
    EXPECT_GE(allowed, 1);
    EXPECT_LE(allowed, 1000);
    std::atomic<int> max_concurrency{0};
    std::vector<std::atomic<int>> seen(1000);
    testing::internal::CaptureStderr();
    parallel_for_tiles(1000, 1, 1000, [&](std::size_t b, std::size_t) {
        ++seen[b];
        int now = tbb::this_task_arena::max_concurrency(), was = max_concurrency.load();
        while (now > was && !max_concurrency.compare_exchange_weak(was, now)) {
        }
    });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), ""); // TBB would warn for 1000
    EXPECT_EQ(max_concurrency.load(), allowed);
    for (std::size_t i = 0; i < seen.size(); ++i)
        ASSERT_EQ(seen[i].load(), 1) << i;
}

TEST(ParallelForTiles, BodyExceptionsPropagateAndBadArgumentsThrow) {
    for (const int threads : {1, 2}) {
        EXPECT_THROW(parallel_for_tiles(100, 10, threads,
                                        [](std::size_t b, std::size_t) {
                                            if (b == 50) throw std::runtime_error("tile 5");
                                        }),
                     std::runtime_error);
    }
    auto nothing = [](std::size_t, std::size_t) {};
    EXPECT_THROW(parallel_for_tiles(10, 0, 1, nothing), Error);
    EXPECT_THROW(parallel_for_tiles(10, 1, 0, nothing), Error);
}

} // namespace
} // namespace kdpack::tools
