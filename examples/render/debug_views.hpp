// The debug view of the kd-tree's work: a heat map of traversal steps per pixel (inner nodes +
// leaves visited by the pixel's primary ray, the QueryContext's counters), the picture that
// shows where the tree is costly. Normals and depth need only primary hits and live in the
// render loop.
#pragma once

#include <cstdint>

#include "image.hpp"
#include "kdpack/scene.hpp"
#include "render_loop.hpp"

namespace kdpack::render {

/// Summary of a step heat map, printed next to it so the colours have a scale.
struct StepSummary {
    std::uint64_t min = 0, max = 0;
    double mean = 0.0;
    std::uint64_t scale = 0; ///< steps drawn at the hot end of the colour map (99th percentile)
    double seconds = 0.0;
};

/// Heat map of kd-tree steps per pixel (pixel-centre rays, single-ray traversal, so every
/// pixel counts only its own ray).
Image render_step_heat_map(const Scene& scene, const RenderJob& job, StepSummary& summary);

/// The colour of t in [0, 1] on a perceptually ordered black-purple-orange-yellow ramp
/// (control points of matplotlib's "inferno").
Rgb heat_color(float t);

} // namespace kdpack::render
