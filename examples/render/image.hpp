// A linear-light RGB float image, the renderer's frame buffer, and its 8-bit sRGB encoding
// for PNG files and pixel comparisons.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace kdpack::render {

/// Linear RGB, one float triple per pixel, rows top to bottom.
struct Rgb {
    float r = 0.0f, g = 0.0f, b = 0.0f;
};

/// width x height pixels, row-major, top row first.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<Rgb> pixels;
    /// true: pixels are linear light, stored with the sRGB curve (renders). false: pixels
    /// are already display values in [0, 1] (debug views, heat maps), stored as they are.
    bool linear = true;

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h)) {}
    Rgb& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    const Rgb& at(int x, int y) const {
        return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

/// 3 bytes per pixel as PNG files store them: clamped to [0, 1], sRGB-encoded if
/// image.linear; NaN becomes 0.
std::vector<std::uint8_t> encode_srgb8(const Image& image);

/// Writes `image` as an 8-bit sRGB PNG (encode_srgb8, kdpack_tools/png.hpp). Throws
/// std::runtime_error naming the path on failure.
void write_png(const std::filesystem::path& path, const Image& image);

} // namespace kdpack::render
