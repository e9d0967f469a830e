// The build's memory check: a build that would exceed the memory the machine (or
// KdBuildOptions::max_memory_bytes) gives is a kdpack::Error before it allocates, instead of
// an OOM kill halfway through (docs/robustness.md, "Scale").
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "kd_build_tree.hpp"
#include "kdpack/error.hpp"

namespace kdpack {
namespace {

/// Peak bytes per input triangle of KdTree::build: the precomputed triangles, the root's
/// event lists, the pointer-free build tree and the flat nodes and blocks that coexist while
/// it is flattened. Measured as the maximum resident set of kdpack-build-stats over the
/// triangle count (docs/robustness.md, "Scale"): 291 for the dragon (1.52 references per
/// triangle), 583 for a 10^6-triangle random soup (3.08); rounded up with room for the
/// larger working set of bigger builds, so that a build is refused only when it would very
/// likely not fit. A high-valence fan at the reference budget (28 references per triangle)
/// peaked at 1.7-2.0 KB: the worst case the budget allows can exceed this by about 1.3x.
constexpr std::size_t kPeakBytesPerTriangle = 1536;

std::size_t soft_limit(int resource) {
    rlimit limit{};
    if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
        return std::numeric_limits<std::size_t>::max();
    return static_cast<std::size_t>(limit.rlim_cur);
}

/// cgroup v2 memory.max of this process's group ("max" or absent: no limit).
std::size_t cgroup_limit() {
    std::ifstream file("/sys/fs/cgroup/memory.max");
    std::string value;
    if (!(file >> value) || value == "max") return std::numeric_limits<std::size_t>::max();
    try {
        return static_cast<std::size_t>(std::stoull(value));
    } catch (const std::exception&) {
        return std::numeric_limits<std::size_t>::max();
    }
}

/// `bytes` in the decimal unit that keeps one decimal meaningful: "1 B", "3.2 KB", "1.5 MB",
/// "2.1 GB" (a fixed MB printed a one-byte limit as "0.0 MB").
std::string readable_bytes(std::size_t bytes) {
    constexpr const char* kUnits[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
    double value = static_cast<double>(bytes);
    std::size_t unit = 0;
    while (value >= 999.95 && unit + 1 < std::size(kUnits)) { // 999.95 KB prints as 1.0 MB
        value /= 1000.0;
        ++unit;
    }
    char text[32];
    if (unit == 0)
        std::snprintf(text, sizeof text, "%zu B", bytes);
    else
        std::snprintf(text, sizeof text, "%.1f %s", value, kUnits[unit]);
    return text;
}

} // namespace

std::size_t kd_build_peak_bytes_estimate(std::size_t triangles) {
    if (triangles > std::numeric_limits<std::size_t>::max() / kPeakBytesPerTriangle)
        return std::numeric_limits<std::size_t>::max();
    return triangles * kPeakBytesPerTriangle;
}

std::size_t kd_machine_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const std::size_t physical =
        pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page)
                              : std::numeric_limits<std::size_t>::max();
    return std::min({physical, soft_limit(RLIMIT_AS), soft_limit(RLIMIT_DATA), cgroup_limit()});
}

namespace detail {

void require_build_memory(std::size_t triangles, const KdBuildOptions& options) {
    const std::size_t limit =
        options.max_memory_bytes != 0 ? options.max_memory_bytes : kd_machine_memory_bytes();
    const std::size_t estimate = kd_build_peak_bytes_estimate(triangles);
    if (estimate <= limit) return;
    throw Error(ErrorCode::out_of_memory,
                "kd-tree build of " + std::to_string(triangles) + " triangles needs about " +
                    readable_bytes(estimate) + ", more than the " + readable_bytes(limit) + " " +
                    (options.max_memory_bytes != 0
                         ? "of KdBuildOptions::max_memory_bytes"
                         : "this machine gives (physical memory and resource limits)"));
}

} // namespace detail
} // namespace kdpack
