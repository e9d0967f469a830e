// PNG output through stb_image_write (Debian's libstb ships the implementation).
#pragma once

#include <filesystem>

#include "image.hpp"

namespace kdpack::render {

/// Writes `image` as an 8-bit sRGB PNG. Throws std::runtime_error naming the path on failure.
void write_png(const std::filesystem::path& path, const Image& image);

} // namespace kdpack::render
