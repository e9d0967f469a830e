// Pixel orders of primary rays: the 2-D Morton (Z) order, in which kdpack-render lays out the
// packets of a tile, and kdpack-bench's tiled order built on it: 16 x 16 pixel tiles, row by
// row, and Morton order inside each tile. Consecutive groups of 4, 8, 16 and 256 rays are then
// 2x2, 4x2, 4x4 and 16x16 pixel blocks, so every packet width and the default scheduling tile
// get compact, coherent footprints, for both engines alike.
#pragma once

#include <cstdint>
#include <vector>

namespace kdpack::tools {

/// The column of the point at 2-D Morton index `index` (>= 0): its even bits (x0 y0 x1 y1 ...).
/// Indices 0, 1, 2, 3, 4, ... are (0,0), (1,0), (0,1), (1,1), (2,0), ..., so every aligned run
/// of 4^k indices is a 2^k x 2^k block and every aligned run of 2 * 4^k a 2^(k+1) x 2^k block.
constexpr int morton_x(int index) {
    auto bits = static_cast<std::uint32_t>(index) & 0x55555555u;
    bits = (bits | bits >> 1) & 0x33333333u;
    bits = (bits | bits >> 2) & 0x0f0f0f0fu;
    bits = (bits | bits >> 4) & 0x00ff00ffu;
    bits = (bits | bits >> 8) & 0x0000ffffu;
    return static_cast<int>(bits);
}
/// The row of the point at 2-D Morton index `index` (>= 0): its odd bits.
constexpr int morton_y(int index) {
    return morton_x(index >> 1);
}

/// Pixel side of a tile of the tiled order.
inline constexpr int kPixelTile = 16;

/// order[i] = y * width + x of the pixel of primary ray i in the tiled order. Tiles cut by the
/// image border keep the Morton order of their remaining pixels. Every pixel appears exactly
/// once.
std::vector<std::uint32_t> tiled_pixel_order(int width, int height);

} // namespace kdpack::tools
