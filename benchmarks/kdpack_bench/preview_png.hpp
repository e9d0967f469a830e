// A PNG of the primary view (normal colours, darkened by distance and by the angle to the
// eye) so that the camera of each scene can be checked by eye.
#pragma once

#include <span>
#include <string>

#include "agreement.hpp"
#include "kdpack/scene.hpp"
#include "workloads.hpp"

namespace kdpack::bench {

/// Writes the image of `hits` (the primary rays' closest hits on `geometries`) to `path`.
/// Throws std::runtime_error if the file cannot be written.
void write_preview_png(const std::string& path, int width, int height,
                       const PrimaryWorkload& primary, const TraceResults& hits,
                       std::span<const SceneGeometry> geometries);

} // namespace kdpack::bench
