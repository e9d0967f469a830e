#include "png_output.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

// No STB_IMAGE_WRITE_IMPLEMENTATION: the shared library libstb.so already provides it.
#include <stb_image_write.h>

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
    std::vector<std::uint8_t> bytes = encode_srgb8(image);
    // Grey images (every shaded render) are stored as one channel: a third of the size.
    int channels = 3;
    bool grey = true;
    for (std::size_t i = 0; grey && i < bytes.size(); i += 3)
        grey = bytes[i] == bytes[i + 1] && bytes[i] == bytes[i + 2];
    if (grey) {
        for (std::size_t i = 0; i < bytes.size() / 3; ++i)
            bytes[i] = bytes[3 * i];
        bytes.resize(bytes.size() / 3);
        channels = 1;
    }
    if (stbi_write_png(path.c_str(), image.width, image.height, channels, bytes.data(),
                       image.width * channels) == 0)
        throw std::runtime_error(path.string() + ": cannot write the PNG file");
}

} // namespace kdpack::render
