#include "kdpack_tools/pixel_order.hpp"

#include <cstddef>

namespace kdpack::tools {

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

} // namespace kdpack::tools
