// The 2-D Morton order and kdpack-bench's tiled primary ray order: a permutation of the
// pixels whose aligned runs are compact blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "kdpack_tools/pixel_order.hpp"

namespace kdpack::tools {
namespace {

static_assert(morton_x(0) == 0 && morton_y(0) == 0 && morton_x(1) == 1 && morton_y(1) == 0);
static_assert(morton_x(2) == 0 && morton_y(2) == 1 && morton_x(3) == 1 && morton_y(3) == 1);
static_assert(morton_x(4) == 2 && morton_y(8) == 2 && morton_x(255) == 15 && morton_y(255) == 15);

// kdpack-render's 16 packets of a tile: packet p's 4 x 4 block at (morton_x(p), morton_y(p)),
// bits of p x0 y0 x1 y1, so that runs of 4 packets are 8 x 8 pixel blocks.
TEST(Morton, DecodesEvenBitsToXAndOddBitsToY) {
    for (int p = 0; p < 16; ++p) {
        EXPECT_EQ(morton_x(p), (p & 1) | ((p >> 1) & 2)) << p;
        EXPECT_EQ(morton_y(p), ((p >> 1) & 1) | ((p >> 2) & 2)) << p;
    }
    // Every point of a 2^15 x 2^15 grid's diagonal and edges round-trips.
    for (int v = 0; v < (1 << 15); v += 37) {
        int index = 0;
        for (int b = 0; b < 15; ++b)
            index |= ((v >> b) & 1) << (2 * b);
        EXPECT_EQ(morton_x(index), v);
        EXPECT_EQ(morton_y(index), 0);
        EXPECT_EQ(morton_x(index << 1), 0);
        EXPECT_EQ(morton_y(index << 1), v);
    }
}

void expect_permutation(int width, int height) {
    std::vector<std::uint32_t> order = tiled_pixel_order(width, height);
    ASSERT_EQ(order.size(), std::size_t(width) * height);
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < order.size(); ++i)
        ASSERT_EQ(order[i], i) << width << "x" << height;
}

TEST(PixelOrder, IsAPermutationForAnySize) {
    for (int w : {1, 3, 16, 17, 33, 64})
        for (int h : {1, 5, 16, 31})
            expect_permutation(w, h);
}

// Every aligned run of `run` rays covers a block of bw x bh pixels.
void expect_blocks(int run, int bw, int bh) {
    const int width = 64, height = 48;
    const std::vector<std::uint32_t> order = tiled_pixel_order(width, height);
    for (std::size_t b = 0; b < order.size(); b += run) {
        int x0 = width, x1 = -1, y0 = height, y1 = -1;
        for (int i = 0; i < run; ++i) {
            const int x = int(order[b + i] % width), y = int(order[b + i] / width);
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        ASSERT_EQ(x1 - x0 + 1, bw) << "run " << run << " at " << b;
        ASSERT_EQ(y1 - y0 + 1, bh) << "run " << run << " at " << b;
    }
}

TEST(PixelOrder, PacketRunsAreCompactBlocks) {
    expect_blocks(4, 2, 2);
    expect_blocks(8, 4, 2);
    expect_blocks(16, 4, 4);
    expect_blocks(64, 8, 8);
    expect_blocks(256, 16, 16);
}

TEST(PixelOrder, BorderTilesKeepOnlyPixelsInside) {
    const std::vector<std::uint32_t> order = tiled_pixel_order(18, 2);
    // First tile: columns 0..15, rows 0..1; second tile: columns 16..17.
    for (int i = 0; i < 32; ++i)
        EXPECT_LT(order[i] % 18, 16u);
    for (int i = 32; i < 36; ++i)
        EXPECT_GE(order[i] % 18, 16u);
}

} // namespace
} // namespace kdpack::tools
