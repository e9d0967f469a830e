// kdpack's query modes over a kdpack::Scene: single rays, 4/8/16-wide packets, streams and
// group queries, and the kernel variants of the packet and group modes.
#pragma once

#include <vector>

#include "kdpack/scene.hpp"
#include "trace_loops.hpp"
#include "trace_mode.hpp"

namespace kdpack::bench {

/// single, packet4, packet8, packet16, stream; closest-hit queries or occlusion queries. The
/// scene must outlive the modes.
std::vector<TraceMode> kdpack_modes(const Scene& scene, bool closest_hit);

/// packetW-kernel, and group16-kernel for W = 16: the packetW and group16 modes on packets
/// prepared from the workload's rays (trace_loops.hpp), for W = 4, 8, 16. `prepared` must
/// outlive the modes, and they must trace the buffer it was made from.
template <int W>
std::vector<TraceMode> kdpack_kernel_modes(const Scene& scene, bool closest_hit,
                                           const PreparedPackets<W>& prepared);

/// single-watertight and packet16-watertight: the single and packet16 modes on a scene built
/// with SceneOptions::watertight (the cost of the watertight mode).
std::vector<TraceMode> kdpack_watertight_modes(const Scene& watertight, bool closest_hit);

} // namespace kdpack::bench
