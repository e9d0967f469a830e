// Single-ray kd-tree traversal: front to back with a fixed-size stack of {node, tmin, tmax}
// (Havran's TA_B^rec, as in pbrt-v4's KdTreeAggregate::Intersect), closest-hit and any-hit.
//
// The ray is first clipped to the scene box; every cell then carries the parametric range
// [tmin, tmax] in which the ray is inside it. Leaf triangles are tested against the whole ray
// window, not just the cell's range: a triangle that straddles several cells can be hit
// beyond the current cell, and such a hit is kept but only ends the traversal once no nearer
// cell remains: hit.t <= the current cell's tmax and <= the tmin of every cell still on the
// stack. In the usual front-to-back order the stacked cells all start after the current one
// ends, so the second condition holds by itself; it matters for a ray lying in a split plane,
// which visits both children over the same range (see below).
#include <cmath>
#include <limits>

#include "kdpack/kd_tree.hpp"
#include "kdpack/slab.hpp"

namespace kdpack {
namespace {

/// Relative distance to a split plane within which a ray parallel to it visits both sides:
/// 4 ulps, comfortably above the rounding of the triangle test's hit point.
constexpr float kPlaneSlack = 4.0f * std::numeric_limits<float>::epsilon();

struct StackEntry {
    std::uint32_t node;
    float tmin, tmax;
    float floor; ///< smallest tmin of this entry and every entry below it
};

/// Whether a ray can be traced at all; everything else is a defined miss.
bool traceable(const Ray& ray) {
    return is_finite(ray.origin) && is_finite(ray.direction) && ray.direction != Vec3{} &&
           ray.tmin <= ray.tmax; // false for a NaN bound
}

} // namespace

template <bool AnyHit, bool Count>
bool KdTree::traverse(const Ray& ray, Hit& hit, KdTraversalStats* stats) const {
    if (blocks_.empty() || !traceable(ray)) return false;
    const Vec3 inv_dir{1.0f / ray.direction.x, 1.0f / ray.direction.y, 1.0f / ray.direction.z};
    const Interval range = kdpack::intersect(clip_bounds_, ray, inv_dir);
    if (range.empty()) return false;

    // The depth limit bounds the stack: at most one entry is pushed per level.
    StackEntry stack[kKdMaxDepth + 1];
    int top = 0;
    const auto push = [&](std::uint32_t node, float t0, float t1) {
        const float floor = top > 0 ? std::fmin(t0, stack[top - 1].floor) : t0;
        stack[top++] = {node, t0, t1, floor};
    };
    // Smallest tmin of the stacked cells (+inf when none is left).
    const auto stack_floor = [&] { return top > 0 ? stack[top - 1].floor : kInfinity; };
    std::uint32_t index = 0;
    float tmin = range.enter, tmax = range.exit;
    bool found = false;
    for (;;) {
        const KdNode node = nodes_[index];
        if (!node.is_leaf()) {
            if constexpr (Count) ++stats->inner_steps;
            const int axis = node.axis();
            const float split = node.split(), origin = ray.origin[axis];
            const float inv = inv_dir[axis];
            const std::uint32_t below = node.below_child(), above = below + 1;
            if (!(std::fabs(inv) < kInfinity)) {
                // Parallel to the plane (D = 0, or so small that 1/D overflows): the ray stays
                // on its origin's side. In the plane it touches both children, whose
                // triangles may lie in or end on the plane, so both are visited; and so they
                // are within a few ulps of it, where the rounding triangle test may report
                // a vertex or edge lying on the plane (see docs/kdtree.md, "Robustness").
                const float slack = kPlaneSlack * std::fabs(split);
                if (origin < split - slack) {
                    index = below;
                } else if (origin > split + slack) {
                    index = above;
                } else {
                    push(above, tmin, tmax);
                    index = below;
                }
                continue;
            }
            // Finite inv and finite operands: t_plane is never NaN (no 0 * inf).
            const float t_plane = (split - origin) * inv;
            const bool below_first = ray.direction[axis] > 0.0f;
            const std::uint32_t near = below_first ? below : above;
            const std::uint32_t far = below_first ? above : below;
            if (t_plane > tmax) {
                index = near;
            } else if (t_plane < tmin) {
                index = far;
            } else {
                push(far, t_plane, tmax);
                index = near;
                tmax = t_plane;
            }
            continue;
        }

        if constexpr (Count) ++stats->leaves;
        const std::uint32_t end = node.first_block() + node.block_count();
        for (std::uint32_t b = node.first_block(); b < end; ++b) {
            const Block& block = blocks_[b];
            for (int lane = 0; lane < kBlockWidth; ++lane) {
                if (!(block.valid_mask & (1u << lane))) continue;
                if constexpr (Count) ++stats->triangle_tests;
                if (kdpack::intersect(block.lane(lane), ray, hit)) {
                    if constexpr (AnyHit) return true;
                    found = true;
                }
            }
        }
        // A hit before this cell's exit and before every stacked cell is final.
        if (found && hit.t <= tmax && hit.t <= stack_floor()) break;
        if (top == 0) break;
        const float remaining_floor = stack[top - 1].floor;
        --top;
        index = stack[top].node;
        tmin = stack[top].tmin;
        tmax = stack[top].tmax;
        if (found && hit.t <= remaining_floor) break;
    }
    return found;
}

bool KdTree::intersect(Ray& ray, Hit& hit) const {
    Hit closest;
    if (!traverse<false, false>(ray, closest, nullptr)) return false;
    hit = closest;
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray) const {
    Hit scratch;
    return traverse<true, false>(ray, scratch, nullptr);
}

bool KdTree::intersect(Ray& ray, Hit& hit, KdTraversalStats& stats) const {
    Hit closest;
    if (!traverse<false, kStatsEnabled>(ray, closest, &stats)) return false;
    hit = closest;
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray, KdTraversalStats& stats) const {
    Hit scratch;
    return traverse<true, kStatsEnabled>(ray, scratch, &stats);
}

} // namespace kdpack
