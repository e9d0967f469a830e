// Internal interfaces between the kd-tree build stages:
//   kd_build_binned.cpp  the build entry: binned SAH splits of the big nodes near the root,
//                        each smaller subtree handed to the event sweep
//   kd_build_events.cpp  event-sweep SAH builder  -> KdBuildTree (pointer-free, child indices)
//   kd_sah.hpp           the cost model both split searches share
//   kd_clip.cpp          perfect-split clipping of a triangle to a voxel
//   kd_flatten.cpp       KdBuildTree -> 8-byte KdNodes + leaf-ordered triangle blocks
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "kd_node.hpp"
#include "kd_tree.hpp"
#include "kdpack/aligned_vector.hpp"
#include "kdpack/box.hpp"
#include "kdpack/error.hpp"
#include "kdpack/kd_build.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/triangle_watertight.hpp"

namespace kdpack::detail {

/// One node of the builder's output. Leaves have axis == kLeaf and hold
/// prims[first, first + count) of the KdBuildTree.
struct KdBuildNode {
    static constexpr std::uint32_t kLeaf = 3;
    std::uint32_t axis = kLeaf;
    float split = 0.0f;
    std::uint32_t below = 0, above = 0; ///< child indices (inner nodes)
    std::uint32_t first = 0, count = 0; ///< reference range (leaves)
};

/// A built tree before flattening: node 0 is the root; leaf references are indices into the
/// triangle list given to build_kd_tree. Deques, because both grow to millions of entries one
/// node at a time and a vector's reallocations were a measurable part of the build.
struct KdBuildTree {
    std::deque<KdBuildNode> nodes;
    std::deque<std::uint32_t> prims;
};

/// The input triangles of a build: triangle i has corners mesh.corner(mesh_tri[i], 0..2).
struct KdBuildInput {
    MeshView mesh;
    std::span<const std::uint32_t> mesh_tri;
};

/// Throws kdpack::Error (invalid_argument) when an option is out of its documented range.
void validate_build_options(const KdBuildOptions& options);

/// The largest coordinate magnitude of `box` (0 for an empty box): KdTree::coordinate_scale()
/// of clip_box(bounds()).
float box_magnitude(const Box3& box);

/// KdTree::clip_bounds() of a tree with bounds `box`: `box` grown by 16 ulps of its largest
/// coordinate magnitude on every side, far more than the rounding of a slab distance, far less
/// than any feature of the scene (an empty box stays empty).
Box3 clip_box(const Box3& box);

/// Throws kdpack::Error (out_of_memory) when the predicted peak of a build of `triangles`
/// triangles exceeds options.max_memory_bytes, or the machine's memory when that is 0
/// (kd_memory.cpp).
void require_build_memory(std::size_t triangles, const KdBuildOptions& options);

/// Throws `error` again with its message prefixed by "geometry <geometry>: ".
[[noreturn]] void rethrow_naming_geometry(const Error& error, std::size_t geometry);

/// Depth limit for `triangle_count` triangles under `options` (see KdBuildOptions::max_depth).
int kd_depth_limit(std::size_t triangle_count, const KdBuildOptions& options);

/// The SAH build with perfect splits over the triangles of `input`, inside the voxel
/// `bounds` (their bounding box): binned splits for nodes with more than
/// `binned_min_references` references, Wald & Havran's O(N log N) event sweep below.
/// Deterministic for any options.threads.
KdBuildTree build_kd_tree(const KdBuildInput& input, const Box3& bounds,
                          const KdBuildOptions& options, std::size_t binned_min_references);

/// One reference of a node: a triangle (an index into the build input) and the bounds of its
/// part inside the node's voxel.
struct KdReference {
    Box3 box;
    std::uint32_t tri = 0;
};

/// What the two builders share: the input, the options, the depth limit, and whether they
/// may spawn TBB tasks (false for options.threads == 1, which runs without TBB).
struct KdBuildContext {
    const KdBuildInput& input;
    const KdBuildOptions& options;
    int depth_limit = 0;
    bool parallel = false;
};

/// Where a subtree starts: its voxel, the depth of its root, and the product of
/// (N_L + N_R) / N over the splits above it (KdBuildOptions::max_references_per_triangle).
struct KdSubtreeRoot {
    Box3 voxel;
    int depth = 0;
    double duplication = 1.0;
};

/// Wald & Havran's O(N log N) event-sweep build of the subtree over `refs` (kd_build_events.cpp):
/// its event lists are made from the references' boxes and sorted once, here.
KdBuildTree build_event_subtree(const KdBuildContext& context, std::vector<KdReference> refs,
                                const KdSubtreeRoot& root);

/// The tree with an inner root splitting axis `axis` at `split` over the subtrees `below` and
/// `above`.
KdBuildTree join_kd_subtrees(std::uint32_t axis, float split, const KdBuildTree& below,
                             const KdBuildTree& above);

/// Bounding box of the part of triangle (a, b, c) inside `voxel`, rounded outwards to float
/// and intersected with `voxel`; empty when the triangle misses the voxel. Computed in double
/// (Sutherland-Hodgman against the six planes), so a triangle lying in a plane keeps a flat box.
Box3 clip_triangle_to_box(Point3 a, Point3 b, Point3 c, const Box3& voxel);

/// The clipped boxes of triangle (a, b, c) in the two children of a split voxel. Should
/// rounding leave both empty (a triangle touching the voxel), both get the triangle's box
/// intersected with their voxel instead, so that the triangle is not lost.
std::array<Box3, 2> clip_triangle_to_children(Point3 a, Point3 b, Point3 c,
                                              const std::array<Box3, 2>& children);

/// What flattening makes: the nodes, each triangle once and the leaves' references to them.
struct FlatTree {
    AlignedVector<KdNode>& nodes;
    AlignedVector<KdTriangle>& triangles;
    AlignedVector<std::uint32_t>& references;
};

/// Flattens `tree` (built over `tris`, inside `bounds`) into 8-byte nodes, with the children of
/// every inner node as an adjacent pair in depth-first order; each referenced triangle once,
/// in the order of its first reference; and each leaf's references, grouped by projection
/// axis. Fills the tree-shape fields of `report` (nodes, leaves, depths, references, SAH
/// cost, bytes). Throws kdpack::Error (invalid_argument) when an index does not fit the
/// node's 30-bit field.
void flatten_kd_tree(const KdBuildTree& tree, std::span<const PrecomputedTriangle> tris,
                     const Box3& bounds, const KdBuildOptions& options, FlatTree& out,
                     KdBuildReport& report);

/// The watertight mode's triangles: for every triangle of `triangles`, its vertices read from
/// `mesh` and the plane of its precomputed terms, index for index, so that the leaves'
/// references serve both. Adds their size to
/// `report` (watertight_bytes, bytes, bytes_per_triangle).
void make_watertight_triangles(std::span<const KdTriangle> triangles, const MeshView& mesh,
                               AlignedVector<WatertightTriangle>& out, KdBuildReport& report);

} // namespace kdpack::detail
