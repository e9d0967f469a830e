// One workload through every engine/mode: validate against the reference, then time.
#pragma once

#include <span>
#include <vector>

#include "agreement.hpp"
#include "embree_build.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/progress.hpp"
#include "options.hpp"
#include "report.hpp"
#include "workloads.hpp"

namespace kdpack::bench {

/// What every workload is run with.
struct BenchSettings {
    const Options& options;
    Tolerance tolerance;
    double mismatch_limit; ///< fraction of rays (hit_mismatch + prim_mismatch) that fails a run
};

/// Name of the reference mode in reports.
inline constexpr const char* kReferenceName = "embree/rtcIntersect1 ROBUST (HIGH)";

/// The reference answers of `workload`: Embree's watertight (ROBUST) single-ray query.
TraceResults trace_reference(const EmbreeEngine& embree, const Workload& workload,
                             const BenchSettings& settings);

/// The reference's full closest hits (with barycentrics, which the secondary ray generators
/// need) of `rays`, on the same tile scheduler as every mode.
std::vector<Hit> trace_reference_hits(const EmbreeEngine& embree, std::span<const Ray> rays,
                                      int threads, std::size_t tile);

/// Traces `workload` with every kdpack and Embree mode, then with the kernel variants of the
/// packet and group modes (W = 4, 8, 16 in turn, both engines on the same prepared packets).
/// Each mode's first run is compared with `reference` (and is the mode's warm-up); then
/// options.reps timed runs follow. Appends the timings and the workload's agreement to
/// `report`. `kdpack_watertight` is the scene of the *-watertight modes.
void bench_workload(const Workload& workload, const TraceResults& reference, const Scene& kdpack,
                    const Scene& kdpack_watertight, const EmbreeEngine& embree,
                    const BenchSettings& settings, const tools::Progress& progress,
                    RunReport& report);

} // namespace kdpack::bench
