#include "tone_map.hpp"

#include <algorithm>

namespace kdpack::render {

float aces_filmic(float x) {
    if (!(x > 0.0f)) return 0.0f; // also NaN
    const float y = x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f);
    return std::min(y, 1.0f);
}

void tone_map(Image& image, float exposure) {
    for (Rgb& p : image.pixels)
        p = {aces_filmic(exposure * p.r), aces_filmic(exposure * p.g), aces_filmic(exposure * p.b)};
}

} // namespace kdpack::render
