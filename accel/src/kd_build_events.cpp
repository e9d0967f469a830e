// The O(N log N) SAH kd-tree builder of Wald & Havran (2006), with perfect splits.
//
// Every node holds, per axis, the sorted list of its triangles' events: "start" and "end" at
// the lower and upper bound of the triangle's (clipped) box, or one "planar" event when the
// box is flat in that axis. Events are sorted once per subtree: at the root of a small scene,
// or at each subtree the binned splits near the root hand over (kd_build_binned.cpp). At
// each node:
//   1. find the cheapest plane: one linear sweep per axis, counting the triangles left of,
//      in, and right of each candidate plane; in-plane (planar) triangles are costed on
//      either side and go to the cheaper one;
//   2. classify the triangles as left-only, right-only or straddling with one more sweep over
//      the chosen axis' events;
//   3. split the event lists: the events of one-sided triangles are copied in order (still
//      sorted), straddling triangles are clipped to each child voxel (kd_clip.cpp) and their
//      few new events are sorted and merged in. Nothing is ever re-sorted as a whole.
// Triangles are renumbered locally at every node, which keeps the per-triangle classification
// private to the node, so that subtrees can be built in parallel without shared state.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <tbb/parallel_invoke.h>

#include "kd_build_tree.hpp"
#include "kd_sah.hpp"

namespace kdpack::detail {
namespace {

// Event types in the order events at the same position must be swept: ends first (those
// triangles are left of the plane), then planar ones (in the plane), then starts.
enum EventType : std::uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };

/// One event: a position on the axis and code = type << 30 | local triangle index. Sorting by
/// (pos, code) orders by position, then type, then triangle: a total order, so every sort and
/// merge is deterministic.
struct Event {
    float pos;
    std::uint32_t code;

    EventType type() const { return static_cast<EventType>(code >> 30); }
    std::uint32_t tri() const { return code & kTriMask; }
    static constexpr std::uint32_t kTriMask = (1u << 30) - 1;
    static Event make(float pos, EventType type, std::uint32_t tri) {
        return {pos, (static_cast<std::uint32_t>(type) << 30) | tri};
    }
    friend bool operator<(const Event& a, const Event& b) {
        return a.pos < b.pos || (a.pos == b.pos && a.code < b.code);
    }
};

using EventLists = std::array<std::vector<Event>, 3>;

/// A voxel waiting to be built: its triangles (indices into the build input; the position in
/// `tris` is the local index events refer to) and its sorted event lists.
struct NodeTask {
    Box3 voxel;
    std::vector<std::uint32_t> tris;
    /// Per triangle, bit k set when its (clipped) box is flat in axis k (one event there
    /// instead of two), so that the children's event lists can be sized exactly.
    std::vector<std::uint8_t> flat;
    EventLists events;
    int depth = 0;
    /// Product of (N_L + N_R) / N over the splits above: how many references the tree holds
    /// per triangle of this voxel (KdBuildOptions::max_references_per_triangle).
    double duplication = 1.0;
};

/// Buffers reused from node to node by one serial build. `spare` holds the emptied tasks of
/// finished nodes: a child takes one instead of allocating its five lists, so that after the
/// first descent a build allocates (and the kernel zero-fills fresh pages) almost never.
/// Reuse only changes capacities, never contents, so the tree does not depend on it.
struct Scratch {
    /// Tasks whose event lists hold more than this are freed, not pooled: the few big nodes
    /// near the root are built once, and pooling their lists kept their memory for the rest
    /// of the build (docs/kdtree.md, "Build": the peak it saves and what it costs).
    static constexpr std::size_t kMaxRecycledEvents = std::size_t{1} << 16;
    std::vector<std::uint8_t> side;
    std::vector<std::uint32_t> remap;
    EventLists fresh[2];
    std::vector<NodeTask> spare;

    NodeTask take() {
        if (spare.empty()) return {};
        NodeTask task = std::move(spare.back());
        spare.pop_back();
        return task;
    }
    void recycle(NodeTask&& task) {
        // A depth-first build has at most two live tasks per level; more spares would only
        // hold memory.
        if (spare.size() >= 2 * static_cast<std::size_t>(kKdMaxDepth)) return;
        std::size_t capacity = 0;
        for (const std::vector<Event>& list : task.events)
            capacity += list.capacity();
        if (capacity > kMaxRecycledEvents) return;
        task.tris.clear();
        task.flat.clear();
        for (std::vector<Event>& list : task.events)
            list.clear();
        spare.push_back(std::move(task));
    }
};

std::uint8_t flat_axes(const Box3& box) {
    std::uint8_t bits = 0;
    for (int k = 0; k < 3; ++k)
        if (box.lo[k] == box.hi[k]) bits |= static_cast<std::uint8_t>(1u << k);
    return bits;
}

/// Appends the events of a triangle with (clipped) box `box` and local index `tri`.
void add_events(EventLists& events, const Box3& box, std::uint32_t tri) {
    for (int k = 0; k < 3; ++k) {
        if (box.lo[k] == box.hi[k]) {
            events[k].push_back(Event::make(box.lo[k], kPlanar, tri));
        } else {
            events[k].push_back(Event::make(box.lo[k], kStart, tri));
            events[k].push_back(Event::make(box.hi[k], kEnd, tri));
        }
    }
}

struct Split {
    float cost = kInfinity;
    int axis = -1;
    float pos = 0.0f;
    bool planar_left = false; ///< in-plane triangles go to the below (left) child
};

class Builder {
  public:
    explicit Builder(const KdBuildContext& context)
        : input_(context.input), sah_(context.options), depth_limit_(context.depth_limit) {}

    /// Builds the subtree of `task` with parallel subtrees near the root.
    KdBuildTree build(NodeTask task, bool parallel) const {
        KdBuildTree tree;
        Scratch scratch;
        const Split split = find_split(task);
        if (split.axis < 0 || !parallel || task.tris.size() < kParallelMinTriangles ||
            task.depth >= kParallelMaxDepth) {
            tree.nodes.emplace_back();
            build_serial(std::move(task), split, tree, 0, scratch);
            return tree;
        }
        // No structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
        std::pair<NodeTask, NodeTask> children = split_task(std::move(task), split, scratch);
        KdBuildTree tb, ta;
        tbb::parallel_invoke([&] { tb = build(std::move(children.first), true); },
                             [&] { ta = build(std::move(children.second), true); });
        return join_kd_subtrees(static_cast<std::uint32_t>(split.axis), split.pos, tb, ta);
    }

  private:
    // Subtrees below this size or depth are built serially by one task: deeper parallelism
    // gains nothing on a few cores and costs a copy of the subtree per parallel level.
    static constexpr std::size_t kParallelMinTriangles = 4096;
    static constexpr int kParallelMaxDepth = 8;

    Point3 corner(std::uint32_t tri, int c) const {
        return input_.mesh.corner(input_.mesh_tri[tri], c);
    }

    /// The cheapest split plane of the task's voxel, or axis = -1 when a leaf is cheaper or
    /// the depth limit is reached.
    Split find_split(const NodeTask& task) const {
        Split best;
        const std::size_t n = task.tris.size();
        if (n == 0 || task.depth >= depth_limit_ || !(task.voxel.surface_area() > 0.0)) return best;
        const std::size_t max_children = sah_.max_children(n, task.duplication);
        for (int k = 0; k < 3; ++k) {
            const float lo = task.voxel.lo[k], hi = task.voxel.hi[k];
            if (!(lo < hi)) continue;
            const SplitAreas areas(task.voxel, k);
            const std::vector<Event>& events = task.events[k];
            std::size_t left = 0, right = n;
            for (std::size_t i = 0; i < events.size();) {
                const float p = events[i].pos;
                // Events at one position, counted by type (ends, planars, starts) in one pass.
                std::size_t at_p[3] = {0, 0, 0};
                for (; i < events.size() && events[i].pos == p; ++i)
                    ++at_p[events[i].type()];
                const std::size_t ends = at_p[kEnd], planars = at_p[kPlanar], starts = at_p[kStart];
                right -= planars + ends;
                // Planes on the voxel boundary would cut off an empty child of zero volume,
                // which the empty bonus would make attractive forever.
                if (lo < p && p < hi && left + planars + right <= max_children) {
                    const float p_below = areas.below(p), p_above = areas.above(p);
                    const float cost_left =
                        sah_.split_cost(p_below, p_above, left + planars, right);
                    const float cost_right =
                        sah_.split_cost(p_below, p_above, left, right + planars);
                    const bool planar_left = cost_left <= cost_right;
                    const float c = planar_left ? cost_left : cost_right;
                    if (c < best.cost) best = {c, k, p, planar_left};
                }
                left += starts + planars;
            }
        }
        // Automatic termination: splitting must beat intersecting everything here.
        if (!sah_.beats_leaf(best.cost, n)) best.axis = -1;
        return best;
    }

    enum Side : std::uint8_t { kBelowOnly = 0, kAboveOnly = 1, kBoth = 2 };

    /// Splits the task's triangles and events into the two children's (steps 2 and 3) and
    /// returns the emptied task to the scratch pool.
    std::pair<NodeTask, NodeTask> split_task(NodeTask task, const Split& split,
                                             Scratch& scratch) const {
        classify_sides(task, split, scratch.side);
        std::array<NodeTask, 2> child = {scratch.take(), scratch.take()};
        make_children(task, split, scratch.side, child);
        EventCounts kept{};
        distribute_triangles(task, scratch, child, kept);
        for (int k = 0; k < 3; ++k)
            distribute_events(task, k, kept, scratch, child);
        const double growth = static_cast<double>(child[0].tris.size() + child[1].tris.size()) /
                              static_cast<double>(task.tris.size());
        for (NodeTask& c : child)
            c.duplication = task.duplication * growth;
        scratch.recycle(std::move(task));
        return {std::move(child[0]), std::move(child[1])};
    }

    /// Events the one-sided triangles carry into each child, per axis.
    using EventCounts = std::size_t[2][3];

    /// side[t]: whether triangle t lies below the plane only (it ends at or before it, or is
    /// planar on the chosen side), above only, or straddles it.
    static void classify_sides(const NodeTask& task, const Split& split,
                               std::vector<std::uint8_t>& side) {
        side.assign(task.tris.size(), kBoth);
        for (const Event& e : task.events[split.axis]) {
            if (e.type() == kEnd && e.pos <= split.pos) {
                side[e.tri()] = kBelowOnly;
            } else if (e.type() == kStart && e.pos >= split.pos) {
                side[e.tri()] = kAboveOnly;
            } else if (e.type() == kPlanar) {
                const bool below = e.pos < split.pos || (e.pos == split.pos && split.planar_left);
                side[e.tri()] = below ? kBelowOnly : kAboveOnly;
            }
        }
    }

    /// The children's voxels and depth, with room for their triangles.
    static void make_children(const NodeTask& task, const Split& split,
                              const std::vector<std::uint8_t>& side,
                              std::array<NodeTask, 2>& child) {
        std::size_t one_sided[3] = {0, 0, 0};
        for (std::uint8_t s : side)
            ++one_sided[s];
        for (int c = 0; c < 2; ++c) {
            child[c].voxel = task.voxel;
            child[c].depth = task.depth + 1;
            child[c].tris.reserve(one_sided[c] + one_sided[kBoth]);
            child[c].flat.reserve(one_sided[c] + one_sided[kBoth]);
        }
        child[kBelowOnly].voxel.hi[split.axis] = split.pos;
        child[kAboveOnly].voxel.lo[split.axis] = split.pos;
    }

    /// Each triangle to its child or children. One-sided triangles keep their events
    /// (counted in `kept`) under a new local index, in parent order so that renumbering keeps
    /// the event order (scratch.remap); each straddling triangle is clipped to each child's
    /// voxel and gets fresh events there from its clipped box (scratch.fresh).
    void distribute_triangles(const NodeTask& task, Scratch& scratch,
                              std::array<NodeTask, 2>& child, EventCounts& kept) const {
        const std::vector<std::uint8_t>& side = scratch.side;
        const std::size_t n = task.tris.size();
        scratch.remap.resize(n);
        for (std::uint32_t t = 0; t < n; ++t) {
            const std::uint32_t tri = task.tris[t];
            if (side[t] != kBoth) {
                NodeTask& c = child[side[t]];
                scratch.remap[t] = static_cast<std::uint32_t>(c.tris.size());
                c.tris.push_back(tri);
                c.flat.push_back(task.flat[t]);
                for (int k = 0; k < 3; ++k)
                    kept[side[t]][k] += (task.flat[t] >> k & 1u) ? 1 : 2;
                continue;
            }
            const std::array<Box3, 2> boxes = clip_triangle_to_children(
                corner(tri, 0), corner(tri, 1), corner(tri, 2), {child[0].voxel, child[1].voxel});
            for (int s = 0; s < 2; ++s) {
                if (boxes[s].empty()) continue;
                const auto local = static_cast<std::uint32_t>(child[s].tris.size());
                add_events(scratch.fresh[s], boxes[s], local);
                child[s].tris.push_back(tri);
                child[s].flat.push_back(flat_axes(boxes[s]));
            }
        }
    }

    /// Axis k of both children: the kept events (renumbered, still sorted) at the front of
    /// the child's exact-size list, then the sorted fresh events merged in from the back. The
    /// copy is branch-free: every event is written to both lists and only the side it belongs
    /// to advances (off the split axis the sides alternate at random and a branch on them
    /// mispredicts about half the time); one slot of slack takes the last write.
    static void distribute_events(const NodeTask& task, int k, const EventCounts& kept,
                                  Scratch& scratch, std::array<NodeTask, 2>& child) {
        const std::vector<std::uint8_t>& side = scratch.side;
        Event* out[2];
        std::size_t fill[2] = {0, 0};
        for (int s = 0; s < 2; ++s) {
            child[s].events[k].resize(kept[s][k] + scratch.fresh[s][k].size() + 1);
            out[s] = child[s].events[k].data();
        }
        for (const Event& e : task.events[k]) {
            const std::uint32_t t = e.tri();
            const Event renumbered{e.pos, (e.code & ~Event::kTriMask) | scratch.remap[t]};
            out[0][fill[0]] = renumbered;
            out[1][fill[1]] = renumbered;
            fill[0] += side[t] == kBelowOnly;
            fill[1] += side[t] == kAboveOnly;
        }
        for (int s = 0; s < 2; ++s) {
            child[s].events[k].pop_back();
            std::vector<Event>& fresh = scratch.fresh[s][k];
            std::sort(fresh.begin(), fresh.end());
            merge_from_back(child[s].events[k], kept[s][k], fresh);
            fresh.clear();
        }
    }

    /// out[0, kept) and `fresh` are sorted; out has room for both. Merges fresh in, from the
    /// back, so that nothing is copied twice.
    static void merge_from_back(std::vector<Event>& out, std::size_t kept,
                                const std::vector<Event>& fresh) {
        std::size_t i = kept, j = fresh.size(), w = out.size();
        while (j > 0) {
            if (i > 0 && fresh[j - 1] < out[i - 1])
                out[--w] = out[--i];
            else
                out[--w] = fresh[--j];
        }
    }

    /// Builds the subtree of `task` into tree.nodes[slot] and nodes appended after it.
    void build_serial(NodeTask task, const Split& split, KdBuildTree& tree, std::size_t slot,
                      Scratch& scratch) const {
        if (split.axis < 0) {
            KdBuildNode& leaf = tree.nodes[slot];
            leaf.first = static_cast<std::uint32_t>(tree.prims.size());
            leaf.count = static_cast<std::uint32_t>(task.tris.size());
            tree.prims.insert(tree.prims.end(), task.tris.begin(), task.tris.end());
            scratch.recycle(std::move(task));
            return;
        }
        auto [below, above] = split_task(std::move(task), split, scratch);
        const auto below_slot = static_cast<std::uint32_t>(tree.nodes.size());
        tree.nodes.resize(tree.nodes.size() + 2);
        tree.nodes[slot] = {
            static_cast<std::uint32_t>(split.axis), split.pos, below_slot, below_slot + 1, 0, 0};
        const Split below_split = find_split(below);
        build_serial(std::move(below), below_split, tree, below_slot, scratch);
        const Split above_split = find_split(above);
        build_serial(std::move(above), above_split, tree, below_slot + 1, scratch);
    }

    const KdBuildInput& input_;
    SahModel sah_;
    int depth_limit_;
};

/// The subtree's root task: the references' triangles, flat axes and the three event lists
/// from their boxes, sorted once.
NodeTask root_task(const std::vector<KdReference>& refs, const KdSubtreeRoot& root, bool parallel) {
    NodeTask task;
    task.voxel = root.voxel;
    task.depth = root.depth;
    task.duplication = root.duplication;
    const std::size_t n = refs.size();
    task.tris.resize(n);
    task.flat.resize(n);
    for (int k = 0; k < 3; ++k)
        task.events[k].reserve(2 * n);
    for (std::uint32_t t = 0; t < n; ++t) {
        task.tris[t] = refs[t].tri;
        task.flat[t] = flat_axes(refs[t].box);
        add_events(task.events, refs[t].box, t);
    }
    const auto sort_axis = [&task](int k) {
        std::sort(task.events[k].begin(), task.events[k].end());
    };
    if (parallel) {
        tbb::parallel_invoke([&] { sort_axis(0); }, [&] { sort_axis(1); }, [&] { sort_axis(2); });
    } else {
        for (int k = 0; k < 3; ++k)
            sort_axis(k);
    }
    return task;
}

} // namespace

KdBuildTree build_event_subtree(const KdBuildContext& context, std::vector<KdReference> refs,
                                const KdSubtreeRoot& root) {
    NodeTask task = root_task(refs, root, context.parallel);
    refs = {}; // the events hold everything the build needs from here on
    return Builder(context).build(std::move(task), context.parallel);
}

KdBuildTree join_kd_subtrees(std::uint32_t axis, float split, const KdBuildTree& below,
                             const KdBuildTree& above) {
    KdBuildTree tree;
    const auto below_base = std::uint32_t{1};
    const auto above_base = static_cast<std::uint32_t>(1 + below.nodes.size());
    tree.nodes.push_back({axis, split, below_base, above_base, 0, 0});
    const auto append = [&tree](const KdBuildTree& sub, std::uint32_t base) {
        const auto prim_base = static_cast<std::uint32_t>(tree.prims.size());
        for (KdBuildNode node : sub.nodes) {
            if (node.axis == KdBuildNode::kLeaf) {
                node.first += prim_base;
            } else {
                node.below += base;
                node.above += base;
            }
            tree.nodes.push_back(node);
        }
        tree.prims.insert(tree.prims.end(), sub.prims.begin(), sub.prims.end());
    };
    append(below, below_base);
    append(above, above_base);
    return tree;
}

} // namespace kdpack::detail
