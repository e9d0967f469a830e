// The order in which primary rays sit in their buffer: 16 x 16 pixel tiles, row by row, and
// Morton (Z) order inside each tile. Consecutive groups of 4, 8, 16 and 256 rays are then
// 2x2, 4x2, 4x4 and 16x16 pixel blocks, so every packet width and the default scheduling
// tile get compact, coherent footprints, for both engines alike.
#pragma once

#include <cstdint>
#include <vector>

namespace kdpack::bench {

/// Pixel side of a tile of the primary ray order.
inline constexpr int kPixelTile = 16;

/// order[i] = y * width + x of the pixel of primary ray i. Tiles cut by the image border keep
/// the Morton order of their remaining pixels. Every pixel appears exactly once.
std::vector<std::uint32_t> tiled_pixel_order(int width, int height);

} // namespace kdpack::bench
