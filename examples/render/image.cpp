#include "image.hpp"

#include <algorithm>
#include <cmath>

#include "kdpack_tools/png.hpp"

namespace kdpack::render {

namespace {

// The sRGB transfer curve (IEC 61966-2-1), so that mid-grey AO reads as mid-grey on screen.
std::uint8_t encode(float value, bool linear) {
    if (!(value > 0.0f)) return 0; // black for <= 0 and NaN (std::clamp would keep a NaN)
    const float c = std::min(value, 1.0f);
    const float s = !linear           ? c
                    : c <= 0.0031308f ? 12.92f * c
                                      : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}

} // namespace

std::vector<std::uint8_t> encode_srgb8(const Image& image) {
    std::vector<std::uint8_t> bytes;
    bytes.reserve(image.pixels.size() * 3);
    for (const Rgb& p : image.pixels) {
        bytes.push_back(encode(p.r, image.linear));
        bytes.push_back(encode(p.g, image.linear));
        bytes.push_back(encode(p.b, image.linear));
    }
    return bytes;
}

void write_png(const std::filesystem::path& path, const Image& image) {
    // Grey images (every shaded render) are stored as one channel: a third of the size.
    tools::write_rgb_png(path, image.width, image.height, encode_srgb8(image));
}

} // namespace kdpack::render
