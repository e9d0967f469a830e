// KdTree::build: validation and precomputation, the event-sweep build, flattening, report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "arena_threads.hpp"
#include "kd_build_tree.hpp"
#include "kd_tree.hpp"
#include "kdpack/error.hpp"
#include "precompute_range.hpp"

namespace kdpack {
namespace {

void validate(const KdBuildOptions& o) {
    const auto fail = [](const char* what) { throw Error(ErrorCode::invalid_argument, what); };
    if (!(std::isfinite(o.traversal_cost) && o.traversal_cost >= 0.0f))
        fail("KdBuildOptions::traversal_cost must be finite and >= 0");
    if (!(std::isfinite(o.intersection_cost) && o.intersection_cost > 0.0f))
        fail("KdBuildOptions::intersection_cost must be finite and > 0");
    if (!(o.empty_bonus > 0.0f && o.empty_bonus <= 1.0f))
        fail("KdBuildOptions::empty_bonus must lie in (0, 1]");
    if (o.max_depth < 0) fail("KdBuildOptions::max_depth must be >= 0 (0 = automatic)");
    if (!(o.max_references_per_triangle >= 1.0f))
        fail("KdBuildOptions::max_references_per_triangle must be >= 1 (+infinity = no limit)");
    if (o.threads < 0) fail("KdBuildOptions::threads must be >= 0 (0 = automatic)");
}

/// The largest coordinate magnitude of `box` (0 for an empty box).
float magnitude(const Box3& box) {
    if (box.empty()) return 0.0f;
    float scale = 0.0f;
    for (int axis = 0; axis < 3; ++axis)
        scale = std::max({scale, std::fabs(box.lo[axis]), std::fabs(box.hi[axis])});
    return scale;
}

/// `box` grown by 16 ulps of its largest coordinate magnitude on every side: far more than
/// the rounding of a slab distance, far less than any feature of the scene.
Box3 padded(const Box3& box) {
    if (box.empty()) return box;
    const float scale = magnitude(box);
    const float pad =
        16.0f * std::numeric_limits<float>::epsilon() * scale + std::numeric_limits<float>::min();
    return box.grown(pad);
}

/// Triangles per precompute task: large enough that joining the chunks costs nothing next to
/// precomputing them, small enough that 2 threads get balanced work from ~100k triangles on.
constexpr std::size_t kPrecomputeChunk = std::size_t(1) << 15;

/// What precomputing a mesh gives the builder: the terms (precompute_mesh's, in prim order),
/// their counts and the bounds of the kept triangles.
struct Precomputed {
    std::vector<PrecomputedTriangle> tris;
    PrecomputeReport counts;
    Box3 bounds;
};

/// precompute_mesh's result, computed in chunks on the build's threads and joined in order,
/// so it is the same for any thread count.
Precomputed precompute_in_parallel(const MeshView& mesh, int threads) {
    detail::require_valid_mesh(mesh);
    const std::size_t count = mesh.triangle_count();
    const std::size_t chunks = (count + kPrecomputeChunk - 1) / kPrecomputeChunk;
    std::vector<Precomputed> parts(chunks);
    tbb::task_arena arena(threads > 0 ? detail::arena_threads(threads)
                                      : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
            Precomputed& part = parts[c];
            const std::size_t first = c * kPrecomputeChunk;
            const std::size_t last = std::min(count, first + kPrecomputeChunk);
            part.tris.reserve(last - first);
            detail::precompute_range(mesh, first, last, part.tris, part.counts);
            for (const PrecomputedTriangle& t : part.tris)
                for (int corner = 0; corner < 3; ++corner)
                    part.bounds.extend(mesh.corner(t.prim, corner));
        });
    });
    Precomputed all;
    std::size_t kept = 0;
    for (const Precomputed& part : parts)
        kept += part.tris.size();
    all.tris.reserve(kept);
    for (const Precomputed& part : parts) {
        all.tris.insert(all.tris.end(), part.tris.begin(), part.tris.end());
        all.counts.input += part.counts.input;
        all.counts.kept += part.counts.kept;
        all.counts.zero_area += part.counts.zero_area;
        all.counts.non_finite += part.counts.non_finite;
        all.counts.out_of_range += part.counts.out_of_range;
        all.bounds.extend(part.bounds);
    }
    return all;
}

} // namespace

KdTree KdTree::build(const MeshView& mesh, const KdBuildOptions& options, bool watertight,
                     std::size_t binned_min_references) {
    const auto start = std::chrono::steady_clock::now();
    validate(options);
    detail::require_build_memory(mesh.triangle_count(), options);
    KdTree tree;
    const Precomputed precomputed = precompute_in_parallel(mesh, options.threads);
    const std::vector<PrecomputedTriangle>& tris = precomputed.tris;
    tree.report_.triangles = precomputed.counts;
    tree.bounds_ = precomputed.bounds;
    // Event codes keep a 30-bit local triangle index.
    if (tris.size() > KdNode::kMaxField)
        throw Error(ErrorCode::invalid_argument, "kd-tree: more than 2^30 - 1 valid triangles");

    std::vector<std::uint32_t> mesh_tri(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i)
        mesh_tri[i] = tris[i].prim;
    tree.report_.max_depth_limit = detail::kd_depth_limit(tris.size(), options);

    detail::KdBuildTree built;
    if (tris.empty()) {
        built.nodes.emplace_back(); // one empty leaf
    } else {
        built =
            detail::build_kd_tree({mesh, mesh_tri}, tree.bounds_, options, binned_min_references);
    }
    detail::FlatTree flat{tree.nodes_, tree.triangles_, tree.references_};
    detail::flatten_kd_tree(built, tris, tree.bounds_, options, flat, tree.report_);
    tree.watertight_ = watertight;
    if (watertight)
        detail::make_watertight_triangles(tree.triangles_, mesh, tree.watertight_triangles_,
                                          tree.report_);
    tree.clip_bounds_ = padded(tree.bounds_);
    tree.coordinate_scale_ = magnitude(tree.clip_bounds_);
    tree.report_.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return tree;
}

namespace detail {

// The pieces of the build that saved trees check a loaded tree against (kd_build_tree.hpp).
void validate_build_options(const KdBuildOptions& options) {
    validate(options);
}

float box_magnitude(const Box3& box) {
    return magnitude(box);
}

Box3 clip_box(const Box3& box) {
    return padded(box);
}

} // namespace detail

} // namespace kdpack
