// Embree 3's query modes over a built scene: rtcIntersect1/rtcOccluded1, the 4/8/16-ray
// packet calls with valid masks (and their kernel variants), and the rtcIntersect1M/
// rtcOccluded1M stream call.
#pragma once

#include <string>
#include <vector>

#include "kdpack_tools/embree_scene.hpp"
#include "trace_loops.hpp"
#include "trace_mode.hpp"

namespace kdpack::bench {

/// rtcIntersect1, 4, 8, 16 and 1M (or the rtcOccluded family for occlusion queries) on
/// `scene`. `coherent` sets RTC_INTERSECT_CONTEXT_FLAG_COHERENT for the packet and stream
/// calls (it has no effect on the single-ray call). `suffix` is appended to every mode name
/// (" MEDIUM", " ROBUST") to tell scene variants apart. The scene must outlive the modes.
std::vector<TraceMode> embree_modes(const tools::EmbreeScene& scene, bool closest_hit,
                                    bool coherent, const std::string& suffix = "");

/// The single-ray mode only (the reference of the agreement check).
TraceMode embree_single_mode(const tools::EmbreeScene& scene, bool closest_hit,
                             const std::string& suffix = "");

/// The 16-wide packet mode only (for the scene variants that are not traced in every mode).
TraceMode embree_packet16_mode(const tools::EmbreeScene& scene, bool closest_hit, bool coherent,
                               const std::string& suffix = "");

/// rtcIntersectW-kernel / rtcOccludedW-kernel (W = 4, 8, 16): the packet mode on packets
/// prepared from the workload's rays, exactly as kdpack_kernel_modes<W> runs kdpack's
/// (trace_loops.hpp). `prepared` must outlive the mode.
template <int W>
TraceMode embree_kernel_mode(const tools::EmbreeScene& scene, bool closest_hit, bool coherent,
                             const PreparedPackets<W>& prepared);

} // namespace kdpack::bench
