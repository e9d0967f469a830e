// Pixel-by-pixel comparison of two renders of the same view (kdpack against Embree).
#pragma once

#include <cstddef>

#include "image.hpp"

namespace kdpack::render {

struct ImageDiff {
    std::size_t pixels = 0;           ///< pixels compared
    std::size_t differing = 0;        ///< pixels whose 8-bit values differ in any channel
    std::size_t differing_over_8 = 0; ///< ... by more than 8 of 255 levels
    int max_difference = 0;           ///< largest channel difference, in 8-bit levels
    /// Dimmed grey copy of `a` with every differing pixel in red (brighter for larger
    /// differences) inside a yellow square ring, so single pixels can be found.
    Image picture;
};

/// Compares the PNG-encoded (8-bit) values of two images of the same size; throws
/// std::invalid_argument if the sizes differ.
ImageDiff compare_images(const Image& a, const Image& b);

} // namespace kdpack::render
