// Flattening: the builder's tree becomes the traversal's 8-byte nodes, each triangle's
// precomputed terms once (in the order the leaves first use them) and the leaves' references,
// and the tree's shape statistics are measured on the way.
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "kd_build_tree.hpp"
#include "kd_tree.hpp"
#include "kdpack/error.hpp"

namespace kdpack::detail {
namespace {

constexpr std::uint32_t kUnplaced = std::numeric_limits<std::uint32_t>::max();

class Flattener {
  public:
    Flattener(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris,
              const KdBuildOptions& options, double root_area, FlatTree& out, KdBuildReport& report)
        : tree_(tree), tris_(tris), options_(options), root_area_(root_area), out_(out),
          report_(report), placed_(tris.size(), kUnplaced) {}

    /// Writes the subtree of tree node `src` (with voxel `voxel`) into nodes[dst].
    void emit(std::uint32_t src, std::size_t dst, const Box3& voxel, int depth) {
        const KdBuildNode& node = tree_.nodes[src];
        const double area_ratio = root_area_ > 0.0 ? voxel.surface_area() / root_area_ : 0.0;
        if (node.axis == KdBuildNode::kLeaf) {
            const std::size_t first = out_.references.size();
            check_field(node.count, "leaf reference count");
            if (first + node.count > 0xffffffffu)
                throw Error(ErrorCode::invalid_argument, "too many references for 32 bits");
            add_references(node);
            out_.nodes[dst] = KdNode::leaf(static_cast<std::uint32_t>(first), node.count);
            ++report_.leaves;
            if (node.count == 0) ++report_.empty_leaves;
            report_.references += node.count;
            report_.max_depth = std::max(report_.max_depth, depth);
            depth_sum_ += depth;
            report_.sah_cost += options_.intersection_cost * node.count * area_ratio;
            return;
        }
        const std::size_t pair = out_.nodes.size();
        check_field(pair, "node index");
        out_.nodes.resize(pair + 2);
        out_.nodes[dst] = KdNode::inner(static_cast<int>(node.axis), node.split,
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

    /// The leaf's references, grouped by projection axis (k = 0, 1, 2; input order within a
    /// group), so that a packet sees runs of one k. A triangle referenced for the first time
    /// gets the next slot of the triangle array: leaves that are close in the tree use
    /// triangles that are close in memory.
    void add_references(const KdBuildNode& node) {
        for (std::uint32_t k = 0; k < 3; ++k)
            for (std::uint32_t i = 0; i < node.count; ++i) {
                const std::uint32_t tri = tree_.prims[node.first + i];
                if (tris_[tri].k != k) continue;
                if (placed_[tri] == kUnplaced) {
                    placed_[tri] = static_cast<std::uint32_t>(out_.triangles.size());
                    out_.triangles.push_back({tris_[tri]});
                }
                out_.references.push_back(placed_[tri]);
            }
    }

    const KdBuildTree& tree_;
    std::span<const PrecomputedTriangle> tris_;
    const KdBuildOptions& options_;
    double root_area_;
    FlatTree& out_;
    KdBuildReport& report_;
    /// Per input triangle, its slot in out_.triangles (kUnplaced until first referenced).
    std::vector<std::uint32_t> placed_;
    double depth_sum_ = 0.0;
};

} // namespace

void flatten_kd_tree(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris,
                     const Box3& bounds, const KdBuildOptions& options, FlatTree& out,
                     KdBuildReport& report) {
    out.nodes.clear();
    out.triangles.clear();
    out.references.clear();
    out.nodes.reserve(tree.nodes.size());
    out.triangles.reserve(tris.size());
    out.references.reserve(tree.prims.size());
    out.nodes.resize(1);
    Flattener flattener(tree, tris, options, bounds.surface_area(), out, report);
    flattener.emit(0, 0, bounds, 0);

    report.nodes = out.nodes.size();
    report.avg_leaf_depth = flattener.depth_sum() / static_cast<double>(report.leaves);
    const std::size_t kept = tris.size();
    const std::size_t full_leaves = report.leaves - report.empty_leaves;
    report.references_per_triangle =
        kept > 0 ? static_cast<double>(report.references) / static_cast<double>(kept) : 0.0;
    report.triangles_per_leaf =
        full_leaves > 0 ? static_cast<double>(report.references) / full_leaves : 0.0;
    report.node_bytes = out.nodes.size() * sizeof(KdNode);
    report.triangle_bytes = out.triangles.size() * sizeof(KdTriangle);
    report.reference_bytes = out.references.size() * sizeof(std::uint32_t);
    report.bytes = report.node_bytes + report.triangle_bytes + report.reference_bytes;
    report.bytes_per_triangle =
        kept > 0 ? static_cast<double>(report.bytes) / static_cast<double>(kept) : 0.0;
}

void make_watertight_triangles(std::span<const KdTriangle> triangles, const MeshView& mesh,
                               AlignedVector<WatertightTriangle>& out, KdBuildReport& report) {
    out.clear();
    out.reserve(triangles.size());
    for (const KdTriangle& t : triangles) {
        const PrecomputedTriangle& terms = t.terms;
        const std::uint32_t prim = terms.prim;
        // The plane is the precomputed terms' own (triangle_plane would compute the same).
        out.push_back({mesh.corner(prim, 0),
                       mesh.corner(prim, 1),
                       mesh.corner(prim, 2),
                       prim,
                       {terms.n_u, terms.n_v, terms.n_d, terms.k}});
    }
    report.watertight_bytes = out.size() * sizeof(WatertightTriangle);
    report.bytes += report.watertight_bytes;
    const std::size_t kept = report.triangles.kept;
    report.bytes_per_triangle =
        kept > 0 ? static_cast<double>(report.bytes) / static_cast<double>(kept) : 0.0;
}

} // namespace kdpack::detail
