// kdpack's query modes over a kdpack::Scene: single rays, 4/8/16-wide packets and streams.
#pragma once

#include <vector>

#include "kdpack/scene.hpp"
#include "trace_mode.hpp"

namespace kdpack::bench {

/// single, packet4, packet8, packet16, stream; closest-hit queries or occlusion queries. The
/// scene must outlive the modes.
std::vector<TraceMode> kdpack_modes(const Scene& scene, bool closest_hit);

/// single-watertight and packet16-watertight: the single and packet16 modes on a scene built
/// with SceneOptions::watertight (the cost of the watertight mode).
std::vector<TraceMode> kdpack_watertight_modes(const Scene& watertight, bool closest_hit);

} // namespace kdpack::bench
