// 8-bit PNG files through stb_image_write (Debian's libstb holds the implementation): the one
// PNG writer of kdpack-render, kdpack-bench --png and kdpack-views.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

namespace kdpack::tools {

/// Writes width x height pixels of `channels` bytes each (1 grey, 3 RGB), rows top to bottom,
/// as a PNG file. Throws std::invalid_argument if `pixels` does not hold exactly that many
/// bytes, std::runtime_error naming the path if the file cannot be written.
void write_png(const std::filesystem::path& path, int width, int height, int channels,
               std::span<const std::uint8_t> pixels);

/// write_png of RGB pixels (3 bytes each), stored as one grey channel when every pixel is
/// grey (r = g = b): the same image in a third of the bytes.
void write_rgb_png(const std::filesystem::path& path, int width, int height,
                   std::span<const std::uint8_t> rgb);

} // namespace kdpack::tools
