#include "image_diff.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace kdpack::render {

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
    return diff;
}

} // namespace kdpack::render
