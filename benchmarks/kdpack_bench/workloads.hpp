// The four ray workloads, generated once per run and traced by every engine and mode:
// primary (camera, closest hit), shadow (primary hit -> point light, any hit), ao (8 cosine
// rays per primary hit within 5 % of the scene diagonal, any hit), diffuse (1 cosine ray per
// primary hit, closest hit, unbounded). The camera and the secondary generators are the
// tools layer's (kdpack_tools/camera.hpp, workloads.hpp), shared with kdpack-render and
// kdpack-traversal-stats, and so is the primary rays' order (kdpack_tools/pixel_order.hpp). Rays
// are cleaned for Embree once (its Debian build asserts on NaN/Inf and tnear < 0), so both
// engines see exactly the same rays.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "agreement.hpp"
#include "kdpack/ray.hpp"
#include "options.hpp"
#include "scene_setup.hpp"

namespace kdpack::bench {

struct Workload {
    std::string name;
    bool closest_hit = true; ///< closest-hit queries (else occlusion)
    bool coherent = false;   ///< Embree's COHERENT context flag for its packet and stream calls
    std::vector<Ray> rays;
};

/// Primary rays in tiled Morton pixel order (kdpack_tools/pixel_order.hpp); pixel[i] is ray i's
/// pixel.
struct PrimaryWorkload {
    Workload workload;
    std::vector<std::uint32_t> pixel;
};

/// options.width x options.height rays through pixel centres of the scene's view.
PrimaryWorkload primary_workload(const BenchScene& scene, const Options& options);

/// "shadow", "ao" or "diffuse" rays from `primary_hits` (hit i of primary ray i, with its
/// barycentrics: the generators place origins by them), in primary ray order. Throws
/// std::invalid_argument for another name.
Workload secondary_workload(const std::string& name, const BenchScene& scene,
                            const PrimaryWorkload& primary, std::span<const Hit> primary_hits);

} // namespace kdpack::bench
