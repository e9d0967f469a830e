// What a kdpack-bench run measured, and its two renderings: the human table on stdout and
// the JSON report (its fields: docs/benchmarks.md, "Method").
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "agreement.hpp"
#include "timing.hpp"

namespace kdpack::bench {

/// Throughput of one engine/mode on one workload.
struct ModeTiming {
    std::string workload;
    std::string engine; ///< "kdpack" or "embree"
    std::string mode;   ///< "single", "packet16", "rtcIntersect1", ...
    std::size_t rays = 0;
    Summary mrays_per_s;
    /// Timed with packets prepared before the runs (TraceMode::kernel), not the whole call.
    bool kernel = false;
};

/// One build configuration of one engine: wall time and memory.
struct BuildTiming {
    std::string engine; ///< "kdpack" or "embree"
    std::string config; ///< "threads=2", "HIGH/FAST", ...
    int samples = 0;    ///< timed builds behind `ms`
    Summary ms;
    std::size_t bytes = 0;      ///< memory held by the built structure
    std::size_t peak_bytes = 0; ///< peak during the build (0 when unknown)
};

/// Agreement of every kdpack mode with the Embree reference on one workload.
struct WorkloadAgreement {
    std::string workload;
    std::string reference; ///< the Embree mode the others are compared with
    Agreement worst;       ///< worst count over the kdpack modes: what passes or fails
    std::vector<std::pair<std::string, Agreement>> by_mode; ///< "kdpack/single", "embree/..."
};

/// One geometry of the scene (geom_id = its index in RunReport::geometries).
struct GeometryInfo {
    std::string path; ///< its --scene file; "" for the built-in scene
    std::size_t triangles = 0;
    std::size_t primary_hits = 0; ///< primary rays whose reference hit is on this geometry
};

struct RunReport {
    std::string scene;
    std::size_t triangles = 0; ///< of all geometries
    std::vector<GeometryInfo> geometries;
    double diagonal = 0.0;
    std::string view; ///< the camera used, as eye/look-at/fov text
    int width = 0, height = 0;
    int threads = 0;
    std::string isa;           ///< kdpack's ISA
    std::string machine;       ///< CPU model name
    std::string date;          ///< UTC, ISO 8601
    double load_average = 0.0; ///< 1-minute load when the run started (shared machine)
    std::string command;
    std::vector<BuildTiming> builds;
    std::size_t kdpack_build = 0; ///< index in `builds` of the kdpack build that was traced
    std::size_t embree_build = 0; ///< index in `builds` of the Embree build that was traced
    std::vector<ModeTiming> results;
    std::vector<WorkloadAgreement> agreement;
    double tolerance_relative = 0.0;
    double tolerance_absolute = 0.0;
    double mismatch_limit = 1e-4;

    /// Whether every workload's kdpack modes agree with Embree within the limit.
    bool passed() const;
};

/// Agreement, build and throughput tables, with ratios to Embree's best mode and to
/// rtcIntersect1/rtcOccluded1 for each workload.
void print_tables(std::ostream& out, const RunReport& report);

/// The JSON report (see docs/benchmarks.md for its fields).
void write_json(std::ostream& out, const RunReport& report);

} // namespace kdpack::bench
