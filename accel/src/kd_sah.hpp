// The SAH cost model of KdBuildOptions (kd_build.hpp), shared by the exact event sweep
// (kd_build_events.cpp) and the binned split search near the root (kd_build_binned.cpp), so
// that both price a split, an empty side and the reference budget the same way.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "kdpack/box.hpp"
#include "kdpack/kd_build.hpp"

namespace kdpack::detail {

class SahModel {
  public:
    explicit SahModel(const KdBuildOptions& options) : options_(options) {}

    /// Cost of a split whose children have surface-area ratios p_below, p_above (to the
    /// parent) and hold n_below, n_above triangles; the empty bonus applies when one is empty.
    float split_cost(float p_below, float p_above, std::size_t n_below, std::size_t n_above) const {
        const float lambda = (n_below == 0 || n_above == 0) ? options_.empty_bonus : 1.0f;
        return lambda * (options_.traversal_cost +
                         options_.intersection_cost * (p_below * static_cast<float>(n_below) +
                                                       p_above * static_cast<float>(n_above)));
    }

    /// Whether a split of cost `cost` beats intersecting the node's n triangles (automatic
    /// termination).
    bool beats_leaf(float cost, std::size_t n) const {
        return cost <= options_.intersection_cost * static_cast<float>(n);
    }

    /// The reference budget: the most triangles the two children of a node of n triangles
    /// and duplication `duplication` may hold in all. A split that duplicates nothing always
    /// fits, also when rounding has put the node's duplication an ulp above the budget. An
    /// integer, so that split searches compare counts without converting them.
    std::size_t max_children(std::size_t n, double duplication) const {
        const double budget =
            static_cast<double>(n) *
            (static_cast<double>(options_.max_references_per_triangle) / duplication);
        return budget >= 0x1p63 ? SIZE_MAX : std::max(n, static_cast<std::size_t>(budget));
    }

  private:
    const KdBuildOptions& options_;
};

/// Surface-area ratios of the two children of `voxel` split at a plane on axis k. Areas in
/// double: a finite voxel's extents reach 2 FLT_MAX, and their products overflow float from
/// about 1e19 on. The ratios are at most 1, so the cost stays in float.
class SplitAreas {
  public:
    /// `voxel` must have a positive surface area.
    SplitAreas(const Box3& voxel, int k)
        : lo_(voxel.lo[k]), hi_(voxel.hi[k]), inv_area_(1.0 / voxel.surface_area()) {
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        const double eu = double{voxel.hi[u]} - voxel.lo[u];
        const double ev = double{voxel.hi[v]} - voxel.lo[v];
        cap_ = eu * ev;
        side_ = eu + ev;
    }
    float below(float p) const {
        return static_cast<float>(2.0 * (cap_ + (double{p} - lo_) * side_) * inv_area_);
    }
    float above(float p) const {
        return static_cast<float>(2.0 * (cap_ + (double{hi_} - p) * side_) * inv_area_);
    }

  private:
    double lo_, hi_, inv_area_, cap_ = 0.0, side_ = 0.0;
};

} // namespace kdpack::detail
