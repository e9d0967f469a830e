// The build entry, and binned SAH splits for the big nodes near the root (min-max binning:
// M. Shevtsov, A. Soupikov and A. Kapustin, "Highly parallel fast KD-tree construction for
// interactive ray tracing of dynamic scenes", Eurographics 2007; the switch to the exact
// build below a node size as in Mitsuba 0.x's gkdtree.h).
//
// A node with more than binned_min_references references keeps them as a plain list
// (triangle + clipped box), with no sorted events. Its split:
//   1. per axis, 128 equal bins over the node's voxel; each reference adds one to the bin its
//      box starts in and one to the bin it ends in (counted per fixed-size chunk, in
//      parallel, the chunks summed in order);
//   2. one sweep over the bin boundaries prices each boundary plane with the exact build's
//      cost model (kd_sah.hpp): left of plane b are the references starting in a bin < b, right
//      of it those not ending in one;
//   3. the best plane's references are classified exactly (in chunks): below only, above
//      only, or straddling; if the exact counts break the reference budget or the plane does
//      not beat a leaf, the node goes to the event sweep instead, which decides exactly;
//   4. the list is partitioned in place: the node's buffer becomes the above child, the
//      below child gets a new one; straddling triangles are clipped to both children's voxels
//      (perfect splits, kd_clip.cpp), in parallel.
// Children at or below the threshold are handed to the event sweep (kd_build_events.cpp),
// which sorts their events once; the two children of every node are built as parallel TBB
// tasks. Nothing depends on the thread count: the counts are integers, the chunks fixed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "arena_threads.hpp"
#include "kd_build_tree.hpp"
#include "kd_sah.hpp"

namespace kdpack::detail {
namespace {

/// Bins per axis, as in Mitsuba 0.x: at 64k references and more, a bin holds hundreds of
/// them, so finer bins would mostly price planes no better than the exact sweep below does.
constexpr int kBins = 128;

/// References per chunk of the parallel passes. Fixed, so that the chunks (and the order
/// their counts are summed in) do not depend on the thread count.
constexpr std::size_t kChunk = std::size_t{1} << 14;

/// Runs body(first, last) over [0, n) in chunks of kChunk: on TBB tasks when `parallel`.
template <typename Body>
void for_each_chunk(std::size_t n, bool parallel, const Body& body) {
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    const auto run = [&](std::size_t c) { body(c * kChunk, std::min(n, (c + 1) * kChunk)); };
    if (parallel) {
        tbb::parallel_for(std::size_t{0}, chunks, run);
    } else {
        for (std::size_t c = 0; c < chunks; ++c)
            run(c);
    }
}

/// The bins of one axis of a voxel: bin b covers [plane(b), plane(b + 1)). On an axis where
/// the voxel is flat every coordinate falls in bin 0 (no plane there is a candidate).
class AxisBins {
  public:
    AxisBins(const Box3& voxel, int k)
        : lo_(voxel.lo[k]), width_((double{voxel.hi[k]} - voxel.lo[k]) / kBins),
          inv_width_(width_ > 0.0 ? 1.0 / width_ : 0.0) {}
    int bin(float x) const {
        const double b = (double{x} - lo_) * inv_width_;
        return static_cast<int>(std::clamp(b, 0.0, double{kBins - 1}));
    }
    float plane(int b) const { return static_cast<float>(lo_ + b * width_); }

  private:
    double lo_, width_, inv_width_;
};

/// Per axis and bin, the references whose box starts in the bin and those whose box ends in it.
struct BinCounts {
    std::array<std::array<std::uint32_t, kBins>, 3> starts{}, ends{};

    void add(const BinCounts& other) {
        for (int k = 0; k < 3; ++k)
            for (int b = 0; b < kBins; ++b) {
                starts[k][b] += other.starts[k][b];
                ends[k][b] += other.ends[k][b];
            }
    }
};

struct Plane {
    int axis = -1;
    float pos = 0.0f;
};

enum Side : std::uint8_t { kBelowOnly = 0, kAboveOnly = 1, kBoth = 2 };

/// Which side(s) of `plane` a reference goes to. A box flat in the plane goes above, as the
/// bins count it (it starts in the bin above the boundary).
Side side_of(const Box3& box, const Plane& plane) {
    if (box.lo[plane.axis] >= plane.pos) return kAboveOnly;
    if (box.hi[plane.axis] <= plane.pos) return kBelowOnly;
    return kBoth;
}

class BinnedBuilder {
  public:
    BinnedBuilder(const KdBuildContext& context, std::size_t min_references)
        : context_(context), sah_(context.options), min_references_(min_references) {}

    KdBuildTree build(std::vector<KdReference> refs, const KdSubtreeRoot& root) const {
        if (refs.size() <= min_references_ || root.depth >= context_.depth_limit ||
            !(root.voxel.surface_area() > 0.0))
            return build_event_subtree(context_, std::move(refs), root);
        std::vector<std::uint8_t> side;
        const std::optional<Plane> plane = choose_plane(refs, root, side);
        if (!plane) return build_event_subtree(context_, std::move(refs), root);
        std::array<KdSubtreeRoot, 2> child_root = {root, root};
        child_root[kBelowOnly].voxel.hi[plane->axis] = plane->pos;
        child_root[kAboveOnly].voxel.lo[plane->axis] = plane->pos;
        const std::size_t n = refs.size();
        std::vector<KdReference> below = partition(refs, side, child_root);
        std::vector<KdReference> above = std::move(refs);
        side = {}; // not needed below: free it before the subtrees are built
        const double growth =
            static_cast<double>(below.size() + above.size()) / static_cast<double>(n);
        for (KdSubtreeRoot& c : child_root) {
            c.depth = root.depth + 1;
            c.duplication = root.duplication * growth;
        }
        KdBuildTree tb, ta;
        const auto build_below = [&] { tb = build(std::move(below), child_root[kBelowOnly]); };
        const auto build_above = [&] { ta = build(std::move(above), child_root[kAboveOnly]); };
        if (context_.parallel) {
            tbb::parallel_invoke(build_below, build_above);
        } else {
            build_below();
            build_above();
        }
        return join_kd_subtrees(static_cast<std::uint32_t>(plane->axis), plane->pos, tb, ta);
    }

  private:
    /// The cheapest bin boundary of the node (steps 1-3), with side[i] the side(s) of
    /// reference i; nullopt when the event sweep should decide.
    std::optional<Plane> choose_plane(const std::vector<KdReference>& refs,
                                      const KdSubtreeRoot& root,
                                      std::vector<std::uint8_t>& side) const {
        const std::size_t n = refs.size();
        const std::size_t max_children = sah_.max_children(n, root.duplication);
        const BinCounts counts = count_bins(refs, root.voxel);
        float best_cost = kInfinity;
        Plane best;
        for (int k = 0; k < 3; ++k) {
            const float lo = root.voxel.lo[k], hi = root.voxel.hi[k];
            if (!(lo < hi)) continue;
            const AxisBins bins(root.voxel, k);
            const SplitAreas areas(root.voxel, k);
            std::size_t started = 0, ended = 0;
            for (int b = 1; b < kBins; ++b) {
                started += counts.starts[k][b - 1];
                ended += counts.ends[k][b - 1];
                const float p = bins.plane(b);
                // As in the exact sweep: no plane on the voxel boundary.
                if (!(lo < p && p < hi) || started + (n - ended) > max_children) continue;
                const float c = sah_.split_cost(areas.below(p), areas.above(p), started, n - ended);
                if (c < best_cost) {
                    best_cost = c;
                    best = {k, p};
                }
            }
        }
        if (best.axis < 0) return std::nullopt;
        const std::array<std::size_t, 3> sides = classify(refs, best, side);
        const std::size_t n_below = sides[kBelowOnly] + sides[kBoth];
        const std::size_t n_above = sides[kAboveOnly] + sides[kBoth];
        const SplitAreas areas(root.voxel, best.axis);
        const float cost =
            sah_.split_cost(areas.below(best.pos), areas.above(best.pos), n_below, n_above);
        if (n_below + n_above > max_children || !sah_.beats_leaf(cost, n)) return std::nullopt;
        return best;
    }

    BinCounts count_bins(const std::vector<KdReference>& refs, const Box3& voxel) const {
        const std::array<AxisBins, 3> bins = {AxisBins(voxel, 0), AxisBins(voxel, 1),
                                              AxisBins(voxel, 2)};
        std::vector<BinCounts> chunk_counts((refs.size() + kChunk - 1) / kChunk);
        for_each_chunk(refs.size(), context_.parallel, [&](std::size_t first, std::size_t last) {
            BinCounts& counts = chunk_counts[first / kChunk];
            for (std::size_t i = first; i < last; ++i)
                for (int k = 0; k < 3; ++k) {
                    ++counts.starts[k][bins[k].bin(refs[i].box.lo[k])];
                    ++counts.ends[k][bins[k].bin(refs[i].box.hi[k])];
                }
        });
        BinCounts total;
        for (const BinCounts& counts : chunk_counts)
            total.add(counts);
        return total;
    }

    /// side[i] for every reference; returns how many go below only, above only and to both.
    std::array<std::size_t, 3> classify(const std::vector<KdReference>& refs, const Plane& plane,
                                        std::vector<std::uint8_t>& side) const {
        side.resize(refs.size());
        std::vector<std::array<std::size_t, 3>> chunk_sides((refs.size() + kChunk - 1) / kChunk);
        for_each_chunk(refs.size(), context_.parallel, [&](std::size_t first, std::size_t last) {
            std::array<std::size_t, 3>& sides = chunk_sides[first / kChunk];
            sides = {0, 0, 0};
            for (std::size_t i = first; i < last; ++i) {
                side[i] = side_of(refs[i].box, plane);
                ++sides[side[i]];
            }
        });
        std::array<std::size_t, 3> total = {0, 0, 0};
        for (const std::array<std::size_t, 3>& sides : chunk_sides)
            for (int s = 0; s < 3; ++s)
                total[s] += sides[s];
        return total;
    }

    /// Step 4: moves the above child's references to the front of `refs` (in order) and
    /// returns the below child's; both with the straddling triangles clipped to their voxel.
    std::vector<KdReference> partition(std::vector<KdReference>& refs,
                                       const std::vector<std::uint8_t>& side,
                                       const std::array<KdSubtreeRoot, 2>& child) const {
        std::vector<KdReference> below;
        /// Per straddling triangle, its index in `below` and in the above child's list.
        std::vector<std::array<std::size_t, 2>> straddling;
        std::size_t kept = 0;
        for (std::size_t i = 0; i < refs.size(); ++i) {
            if (side[i] == kBoth) straddling.push_back({below.size(), kept});
            if (side[i] != kAboveOnly) below.push_back(refs[i]);
            if (side[i] != kBelowOnly) refs[kept++] = refs[i];
        }
        refs.resize(kept);
        const std::array<Box3, 2> voxels = {child[kBelowOnly].voxel, child[kAboveOnly].voxel};
        const KdBuildInput& input = context_.input;
        for_each_chunk(straddling.size(), context_.parallel,
                       [&](std::size_t first, std::size_t last) {
                           for (std::size_t i = first; i < last; ++i) {
                               const auto [at_below, at_above] = straddling[i];
                               const std::uint32_t prim = input.mesh_tri[below[at_below].tri];
                               const std::array<Box3, 2> boxes = clip_triangle_to_children(
                                   input.mesh.corner(prim, 0), input.mesh.corner(prim, 1),
                                   input.mesh.corner(prim, 2), voxels);
                               below[at_below].box = boxes[kBelowOnly];
                               refs[at_above].box = boxes[kAboveOnly];
                           }
                       });
        // A triangle whose clip is empty on a side leaves that side (perfect splits).
        const auto missed = [](const KdReference& r) { return r.box.empty(); };
        std::erase_if(below, missed);
        std::erase_if(refs, missed);
        return below;
    }

    const KdBuildContext& context_;
    SahModel sah_;
    std::size_t min_references_;
};

/// The root's references: every triangle with its box.
std::vector<KdReference> root_references(const KdBuildInput& input, bool parallel) {
    std::vector<KdReference> refs(input.mesh_tri.size());
    for_each_chunk(refs.size(), parallel, [&](std::size_t first, std::size_t last) {
        for (std::size_t t = first; t < last; ++t) {
            refs[t].tri = static_cast<std::uint32_t>(t);
            for (int c = 0; c < 3; ++c)
                refs[t].box.extend(input.mesh.corner(input.mesh_tri[t], c));
        }
    });
    return refs;
}

} // namespace

int kd_depth_limit(std::size_t triangle_count, const KdBuildOptions& options) {
    if (options.max_depth > 0) return std::min(options.max_depth, kKdMaxDepth);
    const double n = static_cast<double>(std::max<std::size_t>(triangle_count, 1));
    return std::min(static_cast<int>(std::lround(8.0 + 1.3 * std::log2(n))), kKdMaxDepth);
}

KdBuildTree build_kd_tree(const KdBuildInput& input, const Box3& bounds,
                          const KdBuildOptions& options, std::size_t binned_min_references) {
    const int depth_limit = kd_depth_limit(input.mesh_tri.size(), options);
    const auto run = [&](bool parallel) {
        const KdBuildContext context{input, options, depth_limit, parallel};
        const BinnedBuilder builder(context, binned_min_references);
        return builder.build(root_references(input, parallel), {bounds, 0, 1.0});
    };
    if (options.threads == 1) return run(false);
    const int threads =
        options.threads > 0 ? arena_threads(options.threads) : tbb::task_arena::automatic;
    tbb::task_arena arena(threads);
    return arena.execute([&] { return run(true); });
}

} // namespace kdpack::detail
