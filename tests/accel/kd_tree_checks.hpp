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

/// The primitive ids a leaf references, in storage order.
inline std::vector<std::uint32_t> leaf_prims(const KdTree& tree, const KdNode& leaf) {
    std::vector<std::uint32_t> prims;
    const auto refs = tree.references();
    for (std::uint32_t r = leaf.first_reference();
         r < leaf.first_reference() + leaf.reference_count() && r < refs.size(); ++r)
        prims.push_back(tree.triangles()[refs[r]].terms.prim);
    return prims;
}

/// Checks the structure of `tree` and returns its leaves in depth-first order.
inline std::vector<LeafInfo> check_structure(const KdTree& tree) {
    std::vector<LeafInfo> leaves;
    std::vector<int> seen(tree.nodes().size(), 0);
    std::uint32_t next_reference = 0;
    const auto triangles = tree.triangles();
    const auto refs = tree.references();
    // Triangles are stored in the order of their first reference, depth first.
    std::uint32_t next_new = 0;
    walk_tree(tree, [&](std::uint32_t index, const KdNode& node, const Box3& voxel, int) {
        ++seen[index];
        if (!node.is_leaf()) {
            EXPECT_LT(voxel.lo[node.axis()], node.split()) << "node " << index;
            EXPECT_GT(voxel.hi[node.axis()], node.split()) << "node " << index;
            return;
        }
        // Leaves own consecutive runs of references, in depth-first order, grouped by k.
        EXPECT_EQ(node.first_reference(), next_reference) << "leaf " << index;
        next_reference = node.first_reference() + node.reference_count();
        LeafInfo leaf{voxel, leaf_prims(tree, node)};
        std::uint32_t last_k = 0;
        for (std::uint32_t r = node.first_reference(); r < next_reference && r < refs.size(); ++r) {
            ASSERT_LT(refs[r], triangles.size()) << "leaf " << index;
            const std::uint32_t k = triangles[refs[r]].terms.k;
            EXPECT_LT(k, 3u);
            EXPECT_GE(k, last_k) << "leaf " << index << ": references not grouped by k";
            last_k = k;
            if (refs[r] >= next_new) {
                EXPECT_EQ(refs[r], next_new) << "triangles not in first-reference order";
                next_new = refs[r] + 1;
            }
        }
        std::vector<std::uint32_t> sorted = leaf.prims;
        std::sort(sorted.begin(), sorted.end());
        EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end())
            << "leaf " << index << " references a triangle twice";
        leaves.push_back(std::move(leaf));
    });
    EXPECT_EQ(next_reference, refs.size());
    EXPECT_EQ(next_new, triangles.size()) << "a stored triangle that no leaf references";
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
            refs[i] = node.reference_count();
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
    EXPECT_LE(r.max_depth, r.max_depth_limit);
    EXPECT_LE(r.max_depth_limit, kKdMaxDepth);
    EXPECT_GE(r.references, kept); // every triangle is referenced at least once
    EXPECT_EQ(tree.references().size(), r.references);
    EXPECT_EQ(tree.triangles().size(), kept); // each kept triangle stored once
    EXPECT_EQ(r.bytes, r.nodes * sizeof(KdNode) + kept * sizeof(KdTriangle) +
                           r.references * sizeof(std::uint32_t) + r.watertight_bytes);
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
        const std::vector<std::uint32_t> prims = leaf_prims(tree, node);
        return std::find(prims.begin(), prims.end(), prim) != prims.end();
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
