// From the path tracer's unbounded linear radiance to the [0, 1] linear values the PNG's sRGB
// curve encodes (image.hpp): an exposure scale, then a filmic curve that rolls highlights off
// smoothly instead of clipping them and keeps the shadows' gradients.
#pragma once

#include "image.hpp"

namespace kdpack::render {

/// The filmic curve: Narkowicz's fit of the ACES reference rendering transform,
/// x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14) clamped to [0, 1]; 0 for x <= 0 or NaN.
float aces_filmic(float x);

/// Every channel of `image` (linear radiance) becomes aces_filmic(exposure * value); the
/// image stays linear, so write_png() still applies the sRGB curve.
void tone_map(Image& image, float exposure);

} // namespace kdpack::render
