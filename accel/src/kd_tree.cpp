// KdTree::build: validation and precomputation, the event-sweep build, flattening, report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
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
    for (KdTriangle& t : tree.triangles_)
        t.n_k = normal_k(mesh.corner(t.terms.prim, 0), mesh.corner(t.terms.prim, 1),
                         mesh.corner(t.terms.prim, 2));
    tree.geometry_starts_.push_back(0);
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

namespace {

/// The meshes of several geometries as one: positions one after the other, each mesh's
/// indices offset by the vertices before it.
struct ConcatenatedMesh {
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;

    explicit ConcatenatedMesh(std::span<const SceneGeometry> geometries) {
        std::uint64_t floats = 0, index_count = 0;
        for (const SceneGeometry& g : geometries) {
            floats += g.mesh.positions.size();
            index_count += g.mesh.indices.size();
        }
        // Indices are uint32 and kInvalidPrim is no triangle.
        if (floats / 3 > std::uint64_t{1} << 32 || index_count / 3 >= kInvalidPrim)
            throw Error(ErrorCode::invalid_argument,
                        "Scene geometries: more than 2^32 vertices or 2^32 - 1 triangles in all");
        positions.reserve(floats);
        indices.reserve(index_count);
        for (const SceneGeometry& g : geometries) {
            const auto offset = static_cast<std::uint32_t>(positions.size() / 3);
            positions.insert(positions.end(), g.mesh.positions.begin(), g.mesh.positions.end());
            for (const std::uint32_t v : g.mesh.indices)
                indices.push_back(v + offset);
        }
    }
    MeshView view() const { return {positions, indices}; }
};

} // namespace

KdTree KdTree::build(std::span<const SceneGeometry> geometries, const KdBuildOptions& options,
                     bool watertight) {
    const std::size_t count = geometries.size();
    if (count == 0) {
        validate(options);
        return {};
    }
    KdTree tree;
    if (count == 1) {
        tree = build(geometries[0].mesh, options, watertight);
    } else {
        // Checked one by one first, so that an error names the geometry.
        for (std::size_t g = 0; g < count; ++g) {
            try {
                detail::require_valid_mesh(geometries[g].mesh);
            } catch (const Error& e) {
                detail::rethrow_naming_geometry(e, g);
            }
        }
        const ConcatenatedMesh mesh(geometries);
        tree = build(mesh.view(), options, watertight);
    }
    tree.geometry_starts_.clear();
    std::uint32_t first = 0;
    for (const SceneGeometry& g : geometries) {
        tree.geometry_starts_.push_back(first);
        first += static_cast<std::uint32_t>(g.mesh.triangle_count());
    }
    const bool masked = std::any_of(geometries.begin(), geometries.end(),
                                    [](const SceneGeometry& g) { return g.mask != 0xffffffffu; });
    if (masked) {
        tree.triangle_masks_.reserve(tree.triangles_.size());
        for (const KdTriangle& t : tree.triangles_)
            tree.triangle_masks_.push_back(geometries[tree.geometry_of(t.terms.prim)].mask);
    }
    return tree;
}

std::uint32_t KdTree::geometry_of(std::uint32_t prim) const {
    const auto after = std::upper_bound(geometry_starts_.begin(), geometry_starts_.end(), prim);
    return static_cast<std::uint32_t>(after - geometry_starts_.begin() - 1);
}

KdTree::Identity KdTree::identify(std::uint32_t triangle) const {
    const KdTriangle& t = triangles_[triangle];
    const std::uint32_t geom = geometry_starts_.size() == 1 ? 0 : geometry_of(t.terms.prim);
    return {t.terms.prim - geometry_starts_[geom], geom, geometric_normal(t.terms, t.n_k)};
}

namespace detail {

void rethrow_naming_geometry(const Error& error, std::size_t geometry) {
    // what() is "kdpack: " and the message.
    constexpr std::size_t kPrefix = sizeof("kdpack: ") - 1;
    throw Error(error.code(), "geometry " + std::to_string(geometry) + ": " +
                                  std::string(error.what()).substr(kPrefix));
}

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
