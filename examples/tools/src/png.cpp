#include "kdpack_tools/png.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

// No STB_IMAGE_WRITE_IMPLEMENTATION: the shared library libstb.so already provides it.
#include <stb/stb_image_write.h>

namespace kdpack::tools {

void write_png(const std::filesystem::path& path, int width, int height, int channels,
               std::span<const std::uint8_t> pixels) {
    if (width < 1 || height < 1 || channels < 1 || channels > 4 ||
        pixels.size() != std::size_t(width) * std::size_t(height) * std::size_t(channels))
        throw std::invalid_argument(path.string() + ": " + std::to_string(pixels.size()) +
                                    " bytes are not " + std::to_string(width) + " x " +
                                    std::to_string(height) + " pixels of " +
                                    std::to_string(channels) + " channels");
    if (stbi_write_png(path.c_str(), width, height, channels, pixels.data(), width * channels) == 0)
        throw std::runtime_error(path.string() + ": cannot write the PNG file");
}

void write_rgb_png(const std::filesystem::path& path, int width, int height,
                   std::span<const std::uint8_t> rgb) {
    bool grey = rgb.size() % 3 == 0;
    for (std::size_t i = 0; grey && i < rgb.size(); i += 3)
        grey = rgb[i] == rgb[i + 1] && rgb[i] == rgb[i + 2];
    if (!grey) {
        write_png(path, width, height, 3, rgb);
        return;
    }
    std::vector<std::uint8_t> one(rgb.size() / 3);
    for (std::size_t i = 0; i < one.size(); ++i)
        one[i] = rgb[3 * i];
    write_png(path, width, height, 1, one);
}

} // namespace kdpack::tools
