// Single-ray kd-tree traversal: front to back with a fixed-size stack of {node, tmin, tmax}
// (Havran's TA_B^rec, as in pbrt-v4's KdTreeAggregate::Intersect), closest-hit and any-hit.
//
// The ray is first clipped to the scene box; every cell then carries the parametric range
// [tmin, tmax] in which the ray is inside it. Leaf triangles are tested against the whole ray
// window, not just the cell's range: a triangle that straddles several cells can be hit
// beyond the current cell, and such a hit is kept but only ends the traversal once no nearer
// cell remains: hit.t <= the current cell's tmax and <= the tmin of every cell still on the
// stack. In the usual front-to-back order the stacked cells all start after the current one
// ends, so the second condition holds by itself; it matters for the overlap below.
//
// Split band (kSplitBand, kd_tree.hpp; docs/kdtree.md, "Robustness"): at a split the ray's
// range is not cut exactly at t_plane: the near child gets [tmin, t_plane + s] and the far
// child [t_plane - s, tmax], s = band / |D_axis|, band = kSplitBand * (max |O| + max |D| *
// |t_plane|), 4 ulps of the largest coordinate of the point where the ray meets the plane (a
// bound of it), not of the whole scene: a large triangle elsewhere (a ground plane) does not
// widen the cells of a small model. A ray passing within rounding of a cell's edge or
// corner thus visits the cell, and a ray lying in (or parallel to and near) a split plane
// visits both children over its whole range. The band is added to split - O before the
// division by D, so D = 0 (1/D = +-inf) needs no special case.
// The packet traversal (traversal/packet_traversal.hpp) makes the same decisions.

// Leaves test their referenced triangles one at a time, in storage order, with the scalar
// projection test (triangle_test.hpp, the reference itself) or, in the watertight mode, the
// scalar watertight test on the same index: a template parameter, chosen once per ray.
// Any-hit returns at the first hit. A closest hit carries the tree's triangle index, turned
// into the caller's prim, geom and Ng once at the end (KdTree::identify). In a masked tree
// (KdTree::masked, another template parameter) a triangle whose geometry mask shares no bit
// with the ray's is skipped before its test.
#include <algorithm>
#include <cmath>

#include "kd_tree.hpp"
#include "kdpack/slab.hpp"
#include "kdpack/triangle_watertight.hpp"
#include "triangle_test.hpp"

namespace kdpack {
namespace {

struct StackEntry {
    std::uint32_t node;
    float tmin, tmax;
    float floor; ///< smallest tmin of this entry and every entry below it
};

// min and max that return b when a is NaN (and so never NaN for a number b): one minss /
// maxss each. std::fmin/fmax have the same result here but are libm calls at -O3 (GCC
// inlines them only under -ffinite-math-only), and a call in the traversal loop spills
// every live float register.
inline float min_or(float a, float b) {
    return a < b ? a : b;
}
inline float max_or(float a, float b) {
    return a > b ? a : b;
}

/// Whether a ray with a non-zero direction can be traced at all; everything else is a
/// defined miss.
bool traceable(const Ray& ray) {
    return is_finite(ray.origin) && is_finite(ray.direction) &&
           ray.tmin <= ray.tmax; // false for a NaN bound
}

} // namespace

template <bool AnyHit, bool Count, bool Watertight, bool Masked>
bool KdTree::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
    // Rays are counted as the packet traversal counts its lanes: after the zero directions.
    if (triangles_.empty() || ray.direction == Vec3{}) return false;
    if constexpr (Count) ++stats->rays;
    if (!traceable(ray)) return false;
    // The ray in the watertight test's form, prepared once (unused by the projection test).
    const WatertightRay sheared = Watertight ? prepare_watertight(ray) : WatertightRay{};
    const Vec3 inv_dir{1.0f / ray.direction.x, 1.0f / ray.direction.y, 1.0f / ray.direction.z};
    const float origin =
        std::max({std::fabs(ray.origin.x), std::fabs(ray.origin.y), std::fabs(ray.origin.z)});
    // The scene box is grown by the band of its own faces: seen from an origin much farther
    // out than the scene is wide (a tiny scene), the slab distances round by more than the
    // box's width and the exact box's interval can come out empty.
    const float box_band = kSplitBand * (coordinate_scale_ + origin);
    const Interval range = kdpack::intersect(clip_bounds_.grown(box_band), ray, inv_dir);
    if (range.empty()) return false;
    // The work of this ray, added to *stats once at the end (a ray is a packet of one lane).
    TraversalStats counted;
    counted.packets = 1;
    struct AddOnExit {
        TraversalStats& counted;
        TraversalStats* stats;
        ~AddOnExit() {
            if constexpr (Count) {
                counted.lane_triangle_tests = counted.triangle_tests;
                counted.active_lane_steps = counted.inner_steps + counted.leaves;
                *stats += counted;
            }
        }
    } add_on_exit{counted, stats};
    // Per axis, the band as a position offset towards the far side:
    // sign(1/D) * kSplitBand * (max |O| + max |D| * |t|) = constant + per_t * |t| (kd_tree.hpp).
    const float reach_scale = std::max(
        {std::fabs(ray.direction.x), std::fabs(ray.direction.y), std::fabs(ray.direction.z)});
    float per_t[3], constant[3];
    for (int axis = 0; axis < 3; ++axis) {
        const float sign = std::copysign(kSplitBand, inv_dir[axis]);
        per_t[axis] = sign * reach_scale;
        constant[axis] = sign * origin;
    }

    // The depth limit bounds the stack: at most one entry is pushed per level.
    StackEntry stack[kKdMaxDepth + 1];
    int top = 0;
    const auto push = [&](std::uint32_t node, float t0, float t1) {
        const float floor = top > 0 ? min_or(t0, stack[top - 1].floor) : t0;
        stack[top++] = {node, t0, t1, floor};
    };
    // Smallest tmin of the stacked cells (+inf when none is left).
    const auto stack_floor = [&] { return top > 0 ? stack[top - 1].floor : kInfinity; };
    std::uint32_t index = 0;
    float tmin = range.enter, tmax = range.exit;
    // The largest |t| of the cell's range, which bounds t_plane in the band (updated with the
    // range, not at every step).
    const auto reach_of = [](float t0, float t1) { return max_or(std::fabs(t0), std::fabs(t1)); };
    float reach = reach_of(tmin, tmax);
    bool found = false;
    for (;;) {
        const KdNode node = nodes_[index];
        if (!node.is_leaf()) {
            if constexpr (Count) ++counted.inner_steps;
            const int axis = node.axis();
            const float inv = inv_dir[axis];
            // The band at the point where the ray meets the plane, t_plane, bounded by the
            // cell's range: a crossing outside it decides nothing, and a parallel lane
            // (t_plane = +-inf, or NaN in the plane: min_or keeps `reach`) is judged by the
            // points of the ray in the cell.
            const float split_offset = node.split() - ray.origin[axis];
            const float t_plane = split_offset * inv;
            const float band = constant[axis] + per_t[axis] * min_or(std::fabs(t_plane), reach);
            // The ends of the near and far ranges, t_plane +- the band in t, with the band
            // added before the division by D: for a parallel lane (1/D = +-inf) they are +-inf,
            // so the ray stays on its origin's side unless it lies in the band, where both
            // children get the whole range; exactly at the band's edge (0 * inf) they are NaN,
            // which max_or/min_or drop: both children, too.
            const float near_end = (split_offset + band) * inv;
            const float far_start = (split_offset - band) * inv;
            const std::uint32_t below = node.below_child(), above = below + 1;
            const bool below_first = inv > 0.0f;
            const std::uint32_t near = below_first ? below : above;
            const std::uint32_t far = below_first ? above : below;
            if (far_start > tmax) {
                index = near;
            } else if (near_end < tmin) {
                index = far;
            } else {
                push(far, max_or(far_start, tmin), tmax);
                index = near;
                tmax = min_or(near_end, tmax);
                reach = reach_of(tmin, tmax);
            }
            continue;
        }

        if constexpr (Count) ++counted.leaves;
        const std::uint32_t end = node.first_reference() + node.reference_count();
        for (std::uint32_t r = node.first_reference(); r < end; ++r) {
            const std::uint32_t t = references_[r];
            if constexpr (Masked)
                if ((ray.mask & triangle_masks_[t]) == 0) continue;
            bool any;
            if constexpr (Watertight)
                any = kdpack::intersect(watertight_triangles_[t], sheared, hit);
            else
                any = intersect_precomputed(triangles_[t].terms, ray, hit);
            if constexpr (Count) ++counted.triangle_tests;
            if (any) {
                if constexpr (AnyHit) return true;
                hit.prim = t;
                found = true;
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
        reach = reach_of(tmin, tmax);
        if (found && hit.t <= remaining_floor) break;
    }
    return found;
}

namespace {

/// The caller's record of a traversal's closest hit on tree triangle closest.prim.
Hit final_hit(const KdTree& tree, const Hit& closest) {
    const KdTree::Identity id = tree.identify(closest.prim);
    return {closest.t, closest.u, closest.v, id.prim, id.geom, id.Ng};
}

} // namespace

bool KdTree::intersect(Ray& ray, Hit& hit) const {
    Hit closest;
    if (!traverse<false, false>(ray, closest, nullptr)) return false;
    hit = final_hit(*this, closest);
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray) const {
    Hit scratch;
    return traverse<true, false>(ray, scratch, nullptr);
}

bool KdTree::intersect(Ray& ray, Hit& hit, TraversalStats& stats) const {
    Hit closest;
    if (!traverse<false, true>(ray, closest, &stats)) return false;
    hit = final_hit(*this, closest);
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray, TraversalStats& stats) const {
    Hit scratch;
    return traverse<true, true>(ray, scratch, &stats);
}

} // namespace kdpack
