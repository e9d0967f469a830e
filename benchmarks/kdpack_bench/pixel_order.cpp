#include "pixel_order.hpp"

#include <cstddef>

namespace kdpack::bench {

namespace {

/// Bits 0..3 of x and y interleaved (x in the even bits): the Morton index inside a tile.
constexpr int morton_x(int index) {
    int x = 0;
    for (int b = 0; b < 4; ++b)
        x |= ((index >> (2 * b)) & 1) << b;
    return x;
}
constexpr int morton_y(int index) {
    return morton_x(index >> 1);
}

static_assert(kPixelTile == 16, "morton_x/morton_y decode 4 bits per axis");
static_assert(morton_x(3) == 1 && morton_y(3) == 1 && morton_x(4) == 2 && morton_y(8) == 2);

} // namespace

std::vector<std::uint32_t> tiled_pixel_order(int width, int height) {
    std::vector<std::uint32_t> order;
    order.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (int ty = 0; ty < height; ty += kPixelTile) {
        for (int tx = 0; tx < width; tx += kPixelTile) {
            for (int m = 0; m < kPixelTile * kPixelTile; ++m) {
                const int x = tx + morton_x(m);
                const int y = ty + morton_y(m);
                if (x < width && y < height)
                    order.push_back(static_cast<std::uint32_t>(y) *
                                        static_cast<std::uint32_t>(width) +
                                    static_cast<std::uint32_t>(x));
            }
        }
    }
    return order;
}

} // namespace kdpack::bench
