#include "image_diff.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace kdpack::render {

namespace {

// A lone differing pixel is invisible in a 512 x 512 picture: draw a yellow ring of radius
// 3 around each one, on pixels that do not differ themselves.
void ring_differences(Image& picture, const std::vector<std::uint8_t>& a,
                      const std::vector<std::uint8_t>& b) {
    const auto differs = [&](int x, int y) {
        const std::size_t i = 3 * (std::size_t(y) * picture.width + x);
        return std::memcmp(&a[i], &b[i], 3) != 0;
    };
    constexpr int kRadius = 3;
    for (int y = 0; y < picture.height; ++y)
        for (int x = 0; x < picture.width; ++x) {
            if (!differs(x, y)) continue;
            for (int dy = -kRadius; dy <= kRadius; ++dy)
                for (int dx = -kRadius; dx <= kRadius; ++dx) {
                    const int px = x + dx, py = y + dy;
                    const bool on_ring = std::max(std::abs(dx), std::abs(dy)) == kRadius;
                    if (on_ring && px >= 0 && py >= 0 && px < picture.width &&
                        py < picture.height && !differs(px, py))
                        picture.at(px, py) = {1.0f, 0.85f, 0.0f};
                }
        }
}

} // namespace

ImageDiff compare_images(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        throw std::invalid_argument("compare_images: the images differ in size");
    const std::vector<std::uint8_t> bytes_a = encode_srgb8(a);
    const std::vector<std::uint8_t> bytes_b = encode_srgb8(b);
    ImageDiff diff;
    diff.pixels = a.pixels.size();
    diff.picture = Image(a.width, a.height);
    diff.picture.linear = false;
    for (std::size_t i = 0; i < diff.pixels; ++i) {
        int largest = 0;
        for (std::size_t c = 0; c < 3; ++c)
            largest =
                std::max(largest, std::abs(int(bytes_a[3 * i + c]) - int(bytes_b[3 * i + c])));
        diff.max_difference = std::max(diff.max_difference, largest);
        const float grey =
            (bytes_a[3 * i] + bytes_a[3 * i + 1] + bytes_a[3 * i + 2]) / (3 * 255.0f);
        Rgb& out = diff.picture.pixels[i];
        if (largest == 0) {
            out = {0.25f * grey, 0.25f * grey, 0.25f * grey};
            continue;
        }
        ++diff.differing;
        if (largest > 8) ++diff.differing_over_8;
        // Even a one-level difference must be visible: start at half brightness.
        out = {0.5f + 0.5f * std::min(1.0f, largest / 64.0f), 0.0f, 0.0f};
    }
    ring_differences(diff.picture, bytes_a, bytes_b);
    return diff;
}

} // namespace kdpack::render
