// Structural checks of a built KdTree shared by the build and real-scene tests.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "kd_test_support.hpp"
#include "kd_tree.hpp"

namespace kdpack::test {

struct LeafInfo {
    Box3 voxel;
    std::vector<std::uint32_t> prims;
};

/// Checks the structure of `tree` and returns its leaves in depth-first order.
inline std::vector<LeafInfo> check_structure(const KdTree& tree) {
    std::vector<LeafInfo> leaves;
    std::vector<int> seen(tree.nodes().size(), 0);
    std::uint32_t next_block = 0;
    walk_tree(tree, [&](std::uint32_t index, const KdNode& node, const Box3& voxel, int) {
        ++seen[index];
        if (!node.is_leaf()) {
            EXPECT_LT(voxel.lo[node.axis()], node.split()) << "node " << index;
            EXPECT_GT(voxel.hi[node.axis()], node.split()) << "node " << index;
            return;
        }
        // Leaves own consecutive runs of blocks, in depth-first order.
        EXPECT_EQ(node.first_block(), next_block) << "leaf " << index;
        next_block = node.first_block() + node.block_count();
        LeafInfo leaf{voxel, {}};
        for (std::uint32_t b = node.first_block(); b < next_block && b < tree.blocks().size();
             ++b) {
            const KdTree::Block& block = tree.blocks()[b];
            EXPECT_LT(block.k, 3u);
            // Real lanes first, then padding that names no primitive.
            EXPECT_NE(block.valid_mask, 0u);
            EXPECT_EQ(block.valid_mask & (block.valid_mask + 1), 0u);
            for (int lane = 0; lane < KdTree::kBlockWidth; ++lane) {
                if (block.valid_mask & (1u << lane)) {
                    EXPECT_EQ(block.lane(lane).k, block.k);
                    leaf.prims.push_back(block.prim[lane]);
                } else {
                    EXPECT_EQ(block.prim[lane], kInvalidPrim);
                }
            }
        }
        std::vector<std::uint32_t> sorted = leaf.prims;
        std::sort(sorted.begin(), sorted.end());
        EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end())
            << "leaf " << index << " references a triangle twice";
        leaves.push_back(std::move(leaf));
    });
    EXPECT_EQ(next_block, tree.blocks().size());
    for (std::size_t i = 0; i < seen.size(); ++i)
        EXPECT_EQ(seen[i], 1) << "node " << i;
    return leaves;
}

/// Every inner node has a non-empty leaf below it.
inline void expect_no_empty_inner_nodes(const KdTree& tree) {
    const auto nodes = tree.nodes();
    std::vector<std::size_t> refs(nodes.size(), 0);
    // Children always come after their parent, so one backward pass sums subtrees.
    for (std::size_t i = nodes.size(); i-- > 0;) {
        const KdNode& node = nodes[i];
        if (node.is_leaf()) {
            for (std::uint32_t b = 0; b < node.block_count(); ++b)
                refs[i] += tree.blocks()[node.first_block() + b].count();
        } else {
            ASSERT_GT(node.below_child(), i);
            refs[i] = refs[node.below_child()] + refs[node.below_child() + 1];
            EXPECT_GT(refs[i], 0u) << "inner node " << i << " has only empty leaves below";
        }
    }
}

inline void expect_report_consistent(const KdTree& tree, std::size_t kept) {
    const KdBuildReport& r = tree.report();
    EXPECT_EQ(r.triangles.kept, kept);
    EXPECT_EQ(r.nodes, tree.nodes().size());
    EXPECT_EQ(r.nodes, 2 * r.leaves - 1); // every inner node has two children
    EXPECT_LE(r.empty_leaves, r.leaves);
    EXPECT_EQ(r.blocks, tree.blocks().size());
    EXPECT_LE(r.max_depth, r.max_depth_limit);
    EXPECT_LE(r.max_depth_limit, kKdMaxDepth);
    EXPECT_GE(r.references, kept); // every triangle is referenced at least once
    std::size_t lanes = 0;
    for (const KdTree::Block& b : tree.blocks())
        lanes += b.count();
    EXPECT_EQ(lanes, r.references);
    EXPECT_EQ(r.bytes, r.nodes * sizeof(KdNode) + r.blocks * sizeof(KdTree::Block));
    EXPECT_GT(r.sah_cost, 0.0);
    EXPECT_GE(r.build_seconds, 0.0);
}

/// Whether the subtree of `index` holds `prim` in the leaf containing p; where p lies within
/// `eps` of a split plane (by rounding, or on a planar triangle, which went to one side) it is
/// enough that either side does.
inline bool leaf_at_point_has(const KdTree& tree, std::uint32_t index, Point3 p, float eps,
                              std::uint32_t prim) {
    const KdNode& node = tree.nodes()[index];
    if (node.is_leaf()) {
        for (std::uint32_t b = 0; b < node.block_count(); ++b) {
            const KdTree::Block& block = tree.blocks()[node.first_block() + b];
            for (int lane = 0; lane < KdTree::kBlockWidth; ++lane)
                if ((block.valid_mask >> lane & 1u) && block.prim[lane] == prim) return true;
        }
        return false;
    }
    const float d = p[node.axis()] - node.split();
    if (d < -eps) return leaf_at_point_has(tree, node.below_child(), p, eps, prim);
    if (d > eps) return leaf_at_point_has(tree, node.below_child() + 1, p, eps, prim);
    return leaf_at_point_has(tree, node.below_child(), p, eps, prim) ||
           leaf_at_point_has(tree, node.below_child() + 1, p, eps, prim);
}

/// Sampled coverage for big scenes: points inside every triangle (its centroid and three
/// points near its corners) are located in the tree, and the leaf holding each point must
/// reference the triangle.
inline void expect_point_coverage(const MeshView& mesh, const KdTree& tree) {
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(mesh, nullptr);
    const float eps = 1e-6f * length(tree.bounds().diagonal());
    std::size_t failures = 0;
    for (const PrecomputedTriangle& tri : tris) {
        const Point3 a = mesh.corner(tri.prim, 0), b = mesh.corner(tri.prim, 1),
                     c = mesh.corner(tri.prim, 2);
        const Point3 samples[4] = {affine(a, b, c, 1.0f / 3, 1.0f / 3), affine(a, b, c, 0.1f, 0.1f),
                                   affine(a, b, c, 0.8f, 0.1f), affine(a, b, c, 0.1f, 0.8f)};
        for (const Point3& p : samples)
            if (!leaf_at_point_has(tree, 0, p, eps, tri.prim) && ++failures <= 5)
                ADD_FAILURE() << "triangle " << tri.prim << " is missing from the leaf at (" << p.x
                              << ", " << p.y << ", " << p.z << ")";
    }
    EXPECT_EQ(failures, 0u);
}

} // namespace kdpack::test
