// Flattening: the builder's tree becomes the traversal's 8-byte nodes and leaf blocks, and
// the tree's shape statistics are measured on the way.
#include <algorithm>
#include <string>
#include <vector>

#include "kd_build_tree.hpp"
#include "kd_tree.hpp"
#include "kdpack/error.hpp"

namespace kdpack::detail {
namespace {

template <int M>
class Flattener {
  public:
    Flattener(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris,
              const KdBuildOptions& options, double root_area, AlignedVector<KdNode>& nodes,
              TriangleBlockVector<M>& blocks, KdBuildReport& report)
        : tree_(tree), tris_(tris), options_(options), root_area_(root_area), nodes_(nodes),
          blocks_(blocks), report_(report) {}

    /// Writes the subtree of tree node `src` (with voxel `voxel`) into nodes_[dst].
    void emit(std::uint32_t src, std::size_t dst, const Box3& voxel, int depth) {
        const KdBuildNode& node = tree_.nodes[src];
        const double area_ratio = root_area_ > 0.0 ? voxel.surface_area() / root_area_ : 0.0;
        if (node.axis == KdBuildNode::kLeaf) {
            leaf_triangles_.clear();
            for (std::uint32_t i = 0; i < node.count; ++i)
                leaf_triangles_.push_back(tris_[tree_.prims[node.first + i]]);
            const std::size_t first = blocks_.size();
            const std::size_t count = append_blocks<M>(blocks_, leaf_triangles_);
            check_field(count, "leaf block count");
            if (blocks_.size() > 0xffffffffu)
                throw Error(ErrorCode::invalid_argument, "too many leaf blocks for 32 bits");
            nodes_[dst] =
                KdNode::leaf(static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(count));
            ++report_.leaves;
            if (node.count == 0) ++report_.empty_leaves;
            report_.references += node.count;
            report_.max_depth = std::max(report_.max_depth, depth);
            depth_sum_ += depth;
            report_.sah_cost += options_.intersection_cost * node.count * area_ratio;
            return;
        }
        const std::size_t pair = nodes_.size();
        check_field(pair, "node index");
        nodes_.resize(pair + 2);
        nodes_[dst] = KdNode::inner(static_cast<int>(node.axis), node.split,
                                    static_cast<std::uint32_t>(pair));
        report_.sah_cost += options_.traversal_cost * area_ratio;
        Box3 below = voxel, above = voxel;
        below.hi[static_cast<int>(node.axis)] = node.split;
        above.lo[static_cast<int>(node.axis)] = node.split;
        emit(node.below, pair, below, depth + 1);
        emit(node.above, pair + 1, above, depth + 1);
    }

    double depth_sum() const { return depth_sum_; }

  private:
    static void check_field(std::size_t value, const char* what) {
        if (value > KdNode::kMaxField)
            throw Error(ErrorCode::invalid_argument,
                        std::string("kd-tree too large: ") + what + " exceeds 30 bits");
    }

    const KdBuildTree& tree_;
    std::span<const PrecomputedTriangle> tris_;
    const KdBuildOptions& options_;
    double root_area_;
    AlignedVector<KdNode>& nodes_;
    TriangleBlockVector<M>& blocks_;
    KdBuildReport& report_;
    std::vector<PrecomputedTriangle> leaf_triangles_;
    double depth_sum_ = 0.0;
};

/// Exactly the number of blocks append_blocks will make: one run per projection axis per leaf.
template <int M>
std::size_t count_blocks(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris) {
    std::size_t blocks = 0;
    for (const KdBuildNode& node : tree.nodes) {
        if (node.axis != KdBuildNode::kLeaf) continue;
        std::size_t per_axis[3] = {0, 0, 0};
        for (std::uint32_t i = 0; i < node.count; ++i)
            ++per_axis[tris[tree.prims[node.first + i]].k];
        for (std::size_t n : per_axis)
            blocks += (n + M - 1) / M;
    }
    return blocks;
}

} // namespace

template <int M>
void flatten_kd_tree(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris,
                     const Box3& bounds, const KdBuildOptions& options,
                     AlignedVector<KdNode>& nodes, TriangleBlockVector<M>& blocks,
                     KdBuildReport& report) {
    nodes.clear();
    blocks.clear();
    nodes.reserve(tree.nodes.size());
    blocks.reserve(count_blocks<M>(tree, tris));
    nodes.resize(1);
    Flattener<M> flattener(tree, tris, options, bounds.surface_area(), nodes, blocks, report);
    flattener.emit(0, 0, bounds, 0);

    report.nodes = nodes.size();
    report.avg_leaf_depth = flattener.depth_sum() / static_cast<double>(report.leaves);
    const std::size_t kept = tris.size();
    const std::size_t full_leaves = report.leaves - report.empty_leaves;
    report.references_per_triangle =
        kept > 0 ? static_cast<double>(report.references) / static_cast<double>(kept) : 0.0;
    report.triangles_per_leaf =
        full_leaves > 0 ? static_cast<double>(report.references) / full_leaves : 0.0;
    report.blocks = blocks.size();
    report.node_bytes = nodes.size() * sizeof(KdNode);
    report.block_bytes = blocks.size() * sizeof(TriangleBlock<M>);
    report.bytes = report.node_bytes + report.block_bytes;
    report.bytes_per_triangle =
        kept > 0 ? static_cast<double>(report.bytes) / static_cast<double>(kept) : 0.0;
}

template <int M>
void make_watertight_blocks(std::span<const TriangleBlock<M>> blocks, const MeshView& mesh,
                            WatertightBlockVector<M>& out, KdBuildReport& report) {
    out.clear();
    out.resize(blocks.size());
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const TriangleBlock<M>& in = blocks[b];
        WatertightBlock<M>& block = out[b];
        // Padding lanes: all vertices at the origin (zero area, never hit), as
        // append_watertight_blocks pads.
        for (int lane = 0; lane < M; ++lane) {
            const bool real = (in.valid_mask >> lane) & 1u;
            for (int v = 0; v < 3; ++v) {
                const Point3 p = real ? mesh.corner(in.prim[lane], v) : Point3{};
                for (int axis = 0; axis < 3; ++axis)
                    block.vertex[v][axis][lane] = p[axis];
            }
            block.prim[lane] = in.prim[lane];
        }
        block.valid_mask = in.valid_mask;
    }
    report.watertight_block_bytes = out.size() * sizeof(WatertightBlock<M>);
    report.bytes += report.watertight_block_bytes;
    const std::size_t kept = report.triangles.kept;
    report.bytes_per_triangle =
        kept > 0 ? static_cast<double>(report.bytes) / static_cast<double>(kept) : 0.0;
}

template void
flatten_kd_tree<KdTree::kBlockWidth>(const KdBuildTree&, std::span<const PrecomputedTriangle>,
                                     const Box3&, const KdBuildOptions&, AlignedVector<KdNode>&,
                                     TriangleBlockVector<KdTree::kBlockWidth>&, KdBuildReport&);
template void make_watertight_blocks<KdTree::kBlockWidth>(
    std::span<const TriangleBlock<KdTree::kBlockWidth>>, const MeshView&,
    WatertightBlockVector<KdTree::kBlockWidth>&, KdBuildReport&);

} // namespace kdpack::detail
