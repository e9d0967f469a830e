// kd-tree build: structural invariants, coverage (every triangle is referenced by every leaf
// it overlaps, and only by those), determinism across thread counts, reports, bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "kd_test_support.hpp"
#include "kd_tree_checks.hpp"
#include "kdpack/error.hpp"
#include "vec3d.hpp"

namespace kdpack {
namespace {

using test::TestMesh;

// --- exact triangle / box overlap (separating axes, Akenine-Moeller 2001), in double -------

using V3 = Vec3d;

/// Whether the triangle and the box [center - half, center + half] share a point.
bool triangle_overlaps_box(const std::array<V3, 3>& tri, const V3& center, const V3& half) {
    std::array<V3, 3> v;
    for (int i = 0; i < 3; ++i)
        v[i] = tri[i] - center;
    const auto separated = [&](const V3& axis) {
        const double len = dot(axis, axis);
        if (len < 1e-30) return false; // degenerate axis: no information
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const V3& p : v) {
            const double d = dot(axis, p);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
        const double r = half[0] * std::fabs(axis[0]) + half[1] * std::fabs(axis[1]) +
                         half[2] * std::fabs(axis[2]);
        return lo > r || hi < -r;
    };
    const std::array<V3, 3> edges = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    for (int k = 0; k < 3; ++k) {
        V3 unit{0, 0, 0};
        unit[k] = 1;
        if (separated(unit)) return false;
        for (const V3& e : edges)
            if (separated(cross(unit, e))) return false;
    }
    return !separated(cross(edges[0], edges[1]));
}

/// The box grown (margin > 0) or shrunk (margin < 0) by |margin| on every side; a side that
/// would invert stays at zero width.
std::pair<V3, V3> center_half(const Box3& box, double margin) {
    V3 c, h;
    for (int k = 0; k < 3; ++k) {
        c[k] = 0.5 * (double(box.lo[k]) + double(box.hi[k]));
        h[k] = std::max(0.0, 0.5 * (double(box.hi[k]) - double(box.lo[k])) + margin);
    }
    return {c, h};
}

std::array<V3, 3> corners(const MeshView& mesh, std::uint32_t prim) {
    std::array<V3, 3> tri;
    for (int c = 0; c < 3; ++c) {
        tri[c] = widen(mesh.corner(prim, c));
    }
    return tri;
}

/// Coverage: a leaf references exactly the triangles that overlap it: every triangle that
/// overlaps the leaf's voxel shrunk by `eps` is referenced, and every referenced triangle
/// overlaps the voxel grown by `eps` (perfect splits drop the others).
void expect_exact_coverage(const TestMesh& mesh, const KdTree& tree,
                           const std::vector<test::LeafInfo>& leaves) {
    const MeshView view = mesh.view();
    const Box3 bounds = tree.bounds();
    const double eps = 1e-5 * length(bounds.diagonal());
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(view, nullptr);
    std::vector<Box3> boxes(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i)
        for (int c = 0; c < 3; ++c)
            boxes[i].extend(view.corner(tris[i].prim, c));
    std::size_t missing = 0, spurious = 0;
    for (const test::LeafInfo& leaf : leaves) {
        const std::set<std::uint32_t> referenced(leaf.prims.begin(), leaf.prims.end());
        const auto [c_in, h_in] = center_half(leaf.voxel, -eps);
        const auto [c_out, h_out] = center_half(leaf.voxel, eps);
        for (std::size_t i = 0; i < tris.size(); ++i) {
            if (intersection(boxes[i], leaf.voxel).empty() && !referenced.count(tris[i].prim))
                continue;
            const std::array<V3, 3> tri = corners(view, tris[i].prim);
            const bool is_ref = referenced.count(tris[i].prim) > 0;
            if (!is_ref && triangle_overlaps_box(tri, c_in, h_in) && ++missing <= 5)
                ADD_FAILURE() << mesh.name << ": triangle " << tris[i].prim
                              << " overlaps a leaf that does not reference it";
            if (is_ref && !triangle_overlaps_box(tri, c_out, h_out) && ++spurious <= 5)
                ADD_FAILURE() << mesh.name << ": triangle " << tris[i].prim
                              << " is referenced by a leaf it does not touch";
        }
    }
    EXPECT_EQ(missing, 0u);
    EXPECT_EQ(spurious, 0u);
}

std::vector<TestMesh> small_scenes() {
    return {test::random_soup(1500, 1), test::icosphere(3), test::cube_grid(5),
            test::flat_soup(500, 2), test::sliver_soup(400, 3)};
}

TEST(KdBuild, StructureCoverageAndReport) {
    for (const TestMesh& mesh : small_scenes()) {
        SCOPED_TRACE(mesh.name);
        const KdTree tree = KdTree::build(mesh.view());
        const std::vector<test::LeafInfo> leaves = test::check_structure(tree);
        test::expect_no_empty_inner_nodes(tree);
        expect_exact_coverage(mesh, tree, leaves);
        test::expect_report_consistent(tree, mesh.triangle_count());
        EXPECT_GT(tree.report().leaves, 1u) << "the scene should have been split";
    }
}

TEST(KdBuild, PerfectSplitsBeatBoxClassification) {
    // Long slivers cross many voxels diagonally: their boxes overlap far more leaves than the
    // triangles themselves, so the coverage test above would fail without clipping. Here we
    // only check the effect is visible in the reference count.
    const TestMesh mesh = test::sliver_soup(400, 3);
    const KdTree tree = KdTree::build(mesh.view());
    const std::vector<test::LeafInfo> leaves = test::check_structure(tree);
    std::size_t box_overlaps = 0;
    const MeshView view = mesh.view();
    for (const test::LeafInfo& leaf : leaves)
        for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
            Box3 box;
            for (int c = 0; c < 3; ++c)
                box.extend(view.corner(t, c));
            const Box3 o = intersection(box, leaf.voxel);
            if (!o.empty() && o.diagonal().x * o.diagonal().y * o.diagonal().z > 0.0f)
                ++box_overlaps;
        }
    EXPECT_LT(tree.report().references, box_overlaps / 2);
}

template <class T>
bool same_bytes(std::span<const T> a, std::span<const T> b) {
    // memcmp of an empty array's null data() is undefined, even for 0 bytes.
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size_bytes()) == 0);
}

bool same_tree(const KdTree& a, const KdTree& b) {
    return same_bytes(a.nodes(), b.nodes()) && same_bytes(a.triangles(), b.triangles()) &&
           same_bytes(a.references(), b.references());
}

TEST(KdBuild, DeterministicAcrossThreadCounts) {
    // Big enough for parallel subtrees (the builder goes parallel above 4096 triangles).
    const TestMesh mesh = test::random_soup(20000, 7);
    KdBuildOptions serial;
    serial.threads = 1;
    const KdTree reference = KdTree::build(mesh.view(), serial);
    for (int threads : {2, 0}) {
        KdBuildOptions options;
        options.threads = threads;
        const KdTree tree = KdTree::build(mesh.view(), options);
        EXPECT_TRUE(same_tree(reference, tree)) << "threads = " << threads;
    }
    // And a rebuild with the same options gives the same tree.
    EXPECT_TRUE(same_tree(reference, KdTree::build(mesh.view(), serial)));
}

// --- binned splits near the root (kd_build_binned.cpp) -------------------------------------

/// A threshold low enough that the small scenes get several binned levels above the sweep.
constexpr std::size_t kLowBinnedThreshold = 200;

KdTree build_binned_from(const TestMesh& mesh, std::size_t threshold, KdBuildOptions options = {},
                         int threads = 0) {
    options.threads = threads;
    return KdTree::build(mesh.view(), options, false, threshold);
}

TEST(KdBinnedBuild, LowThresholdTreesAreExactlyCoveredAndMatchBruteForce) {
    std::size_t binned_differently = 0;
    for (const TestMesh& mesh : small_scenes()) {
        SCOPED_TRACE(mesh.name);
        const KdTree tree = build_binned_from(mesh, kLowBinnedThreshold);
        const KdTree exact = build_binned_from(mesh, SIZE_MAX);
        // The symmetric scenes' best planes can be bin boundaries: the same tree.
        binned_differently += same_tree(tree, exact) ? 0 : 1;
        const std::vector<test::LeafInfo> leaves = test::check_structure(tree);
        test::expect_no_empty_inner_nodes(tree);
        expect_exact_coverage(mesh, tree, leaves);
        test::expect_report_consistent(tree, mesh.triangle_count());
        const std::vector<Ray> rays = test::random_rays(test::mesh_bounds(mesh.view()), 4000, 3);
        EXPECT_GT(
            test::expect_matches_brute_force(tree, test::BruteForce(mesh.view()), rays, mesh.name),
            400u);
        // Binning prices fewer planes than the sweep, but near the root only: the tree's
        // SAH cost stays close to the exact build's.
        EXPECT_LT(tree.report().sah_cost, 1.15 * exact.report().sah_cost);
    }
    EXPECT_GE(binned_differently, 3u) << "the binned path was not taken";
}

TEST(KdBinnedBuild, DeterministicAcrossThreadCounts) {
    // Binned levels, then parallel event-sweep subtrees below them.
    const TestMesh mesh = test::random_soup(20000, 7);
    const KdTree reference = build_binned_from(mesh, 2000, {}, 1);
    for (int threads : {2, 0})
        EXPECT_TRUE(same_tree(reference, build_binned_from(mesh, 2000, {}, threads)))
            << "threads = " << threads;
}

TEST(KdBinnedBuild, TheDefaultThresholdBinsSceneAboveIt) {
    // Just above kKdBinnedMinReferences triangles: the root is binned with the default
    // threshold, its children go to the sweep.
    const TestMesh mesh = test::random_soup(detail::kKdBinnedMinReferences + 4000, 13);
    const KdTree tree = KdTree::build(mesh.view());
    const KdTree exact = build_binned_from(mesh, SIZE_MAX);
    EXPECT_FALSE(same_tree(tree, exact)) << "the root was not binned";
    test::check_structure(tree);
    test::expect_report_consistent(tree, mesh.triangle_count());
    EXPECT_LT(tree.report().sah_cost, 1.05 * exact.report().sah_cost);
    const std::vector<Ray> rays = test::random_rays(test::mesh_bounds(mesh.view()), 1000, 9);
    EXPECT_GT(
        test::expect_matches_brute_force(tree, test::BruteForce(mesh.view()), rays, mesh.name),
        500u);
}

TEST(KdBinnedBuild, TheReferenceBudgetAndDepthLimitHold) {
    // The fan's splits all duplicate: binning must respect the budget as the sweep does.
    const TestMesh fan = test::disc_fan(1024);
    for (float budget : {KdBuildOptions{}.max_references_per_triangle, 8.0f, 1.0f}) {
        SCOPED_TRACE(budget);
        KdBuildOptions options;
        options.max_references_per_triangle = budget;
        const KdTree tree = build_binned_from(fan, 64, options);
        EXPECT_LE(static_cast<double>(tree.report().references),
                  static_cast<double>(budget) * static_cast<double>(fan.triangle_count()));
        expect_exact_coverage(fan, tree, test::check_structure(tree));
    }
    KdBuildOptions shallow;
    shallow.max_depth = 2;
    const TestMesh soup = test::random_soup(3000, 11);
    const KdTree limited = build_binned_from(soup, 64, shallow);
    EXPECT_EQ(limited.report().max_depth, 2);
    expect_exact_coverage(soup, limited, test::check_structure(limited));
}

// The precompute runs in chunks of 32k triangles on the build's threads: with several
// chunks and rejected triangles scattered through them, the kept triangles, their order and
// the counts are those of one serial precompute_mesh call, whatever the thread count.
TEST(KdBuild, ParallelPrecomputeJoinsChunksInOrder) {
    TestMesh mesh = test::random_soup(70000, 11);
    for (std::size_t tri = 500; tri < 70000; tri += 997) { // collapse: zero area
        const std::uint32_t a = mesh.indices[3 * tri];
        for (int c = 1; c < 3; ++c)
            mesh.indices[3 * tri + c] = a;
    }
    mesh.positions[3 * mesh.indices[3 * 40000 + 1]] = std::nanf(""); // non-finite
    PrecomputeReport serial_counts;
    const std::vector<PrecomputedTriangle> serial = precompute_mesh(mesh.view(), &serial_counts);
    ASSERT_GT(serial_counts.zero_area, 60u);
    ASSERT_EQ(serial_counts.non_finite, 1u);
    for (int threads : {1, 2}) {
        KdBuildOptions options;
        options.threads = threads;
        const KdTree tree = KdTree::build(mesh.view(), options);
        const PrecomputeReport& counts = tree.report().triangles;
        EXPECT_EQ(counts.input, serial_counts.input) << threads;
        EXPECT_EQ(counts.kept, serial_counts.kept) << threads;
        EXPECT_EQ(counts.zero_area, serial_counts.zero_area) << threads;
        EXPECT_EQ(counts.non_finite, serial_counts.non_finite) << threads;
        // Every kept triangle is in the tree once, with serial precompute's terms.
        ASSERT_EQ(tree.triangles().size(), serial.size()) << threads;
        std::vector<std::uint32_t> prims;
        for (const KdTriangle& t : tree.triangles())
            prims.push_back(t.terms.prim);
        std::sort(prims.begin(), prims.end());
        for (std::size_t i = 0; i < serial.size(); ++i)
            ASSERT_EQ(prims[i], serial[i].prim) << threads << " at " << i;
    }
}

TEST(KdBuild, MoreThreadsThanTbbAllowsBuildSilentlyTheSameTree) {
    // 1000 threads on a machine with a few: the arena is capped at what TBB allows, so TBB
    // prints no warning (the library must not print), and the tree is the 2-thread one.
    const TestMesh mesh = test::random_soup(20000, 7);
    KdBuildOptions two;
    two.threads = 2; // the first arena of the process sets TBB's worker limit
    const KdTree reference = KdTree::build(mesh.view(), two);
    KdBuildOptions many;
    many.threads = 1000;
    testing::internal::CaptureStderr();
    const KdTree tree = KdTree::build(mesh.view(), many);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_TRUE(same_tree(reference, tree));
}

TEST(KdBuild, OptionsChangeTheTree) {
    const TestMesh mesh = test::random_soup(3000, 11);
    const KdTree standard = KdTree::build(mesh.view());
    KdBuildOptions shallow;
    shallow.max_depth = 3;
    const KdTree limited = KdTree::build(mesh.view(), shallow);
    EXPECT_EQ(limited.report().max_depth_limit, 3);
    EXPECT_LE(limited.report().max_depth, 3);
    EXPECT_LT(limited.report().nodes, standard.report().nodes);
    KdBuildOptions costly_steps;
    costly_steps.traversal_cost = 1000.0f;
    EXPECT_LT(KdTree::build(mesh.view(), costly_steps).report().nodes, standard.report().nodes);
    // The automatic depth limit is round(8 + 1.3 log2 N).
    EXPECT_EQ(standard.report().max_depth_limit,
              static_cast<int>(std::lround(8.0 + 1.3 * std::log2(3000.0))));
    KdBuildOptions deep;
    deep.max_depth = 1000;
    EXPECT_EQ(KdTree::build(mesh.view(), deep).report().max_depth_limit, kKdMaxDepth);
}

TEST(KdBuild, TheReferenceBudgetBoundsDuplication) {
    // Around a vertex shared by many triangles every voxel holds a piece of all of them, and
    // the SAH keeps cutting: unbounded, a 1024-triangle fan gets over 200 references per
    // triangle (docs/robustness.md, "High-valence vertices"). The budget R must bound the
    // whole tree's references by R * N, keep exact coverage and find the brute-force hits.
    const TestMesh fan = test::disc_fan(1024);
    const test::BruteForce reference(fan.view());
    std::vector<Ray> rays = test::random_rays(test::mesh_bounds(fan.view()), 3000, 5);
    for (int i = 0; i < 1000; ++i) // straight down onto the disc, densest near the centre
        rays.push_back(Ray::half_line(
            {0.001f * i * std::cos(0.37f * i), 0.001f * i * std::sin(0.37f * i), 1.0f},
            {0.0f, 0.0f, -1.0f}));
    KdBuildOptions unbounded;
    unbounded.max_references_per_triangle = kInfinity;
    const KdTree blown_up = KdTree::build(fan.view(), unbounded);
    EXPECT_GT(blown_up.report().references, 100u * fan.triangle_count());
    for (float budget : {KdBuildOptions{}.max_references_per_triangle, 8.0f, 1.0f}) {
        SCOPED_TRACE(budget);
        KdBuildOptions options;
        options.max_references_per_triangle = budget;
        const KdTree tree = KdTree::build(fan.view(), options);
        EXPECT_LE(static_cast<double>(tree.report().references),
                  static_cast<double>(budget) * static_cast<double>(fan.triangle_count()));
        expect_exact_coverage(fan, tree, test::check_structure(tree));
        EXPECT_GT(test::expect_matches_brute_force(tree, reference, rays, fan.name), 1000u);
    }
    // A budget of 1 still allows the splits that duplicate nothing: small triangles in the
    // cells of a grid are separated by the planes between the cells, and then each of them is
    // referenced exactly once.
    TestMesh grid{"grid", {}, {}};
    for (int x = 0; x < 4; ++x)
        for (int y = 0; y < 4; ++y)
            for (int z = 0; z < 4; ++z) {
                const Point3 p{float(x), float(y), float(z)};
                grid.add_triangle(p, p + Vec3{0.1f, 0, 0}, p + Vec3{0, 0.1f, 0.05f});
            }
    KdBuildOptions no_duplicates;
    no_duplicates.max_references_per_triangle = 1.0f;
    const KdTree tree = KdTree::build(grid.view(), no_duplicates);
    EXPECT_EQ(tree.report().references, grid.triangle_count());
    EXPECT_GT(tree.report().leaves - tree.report().empty_leaves, 16u);
}

TEST(KdBuild, DegenerateTrianglesAreExcludedAndCounted) {
    TestMesh mesh = test::random_soup(200, 5);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    mesh.add_triangle({0, 0, 0}, {1, 1, 1}, {2, 2, 2});                   // collinear
    mesh.add_triangle({0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {1, 0, 0}); // repeated vertex
    mesh.add_triangle({nan, 0, 0}, {1, 0, 0}, {0, 1, 0});
    mesh.add_triangle({kInfinity, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const KdTree tree = KdTree::build(mesh.view());
    const KdBuildReport& r = tree.report();
    EXPECT_EQ(r.triangles.input, 204u);
    EXPECT_EQ(r.triangles.kept, 200u);
    EXPECT_EQ(r.triangles.zero_area, 2u);
    EXPECT_EQ(r.triangles.non_finite, 2u);
    for (const KdTriangle& t : tree.triangles())
        EXPECT_LT(t.terms.prim, 200u);
    // The NaN/Inf vertices do not leak into the bounds.
    EXPECT_TRUE(is_finite(tree.bounds().lo) && is_finite(tree.bounds().hi));
}

TEST(KdBuild, EmptyScenesGiveEmptyTrees) {
    TestMesh degenerate;
    degenerate.add_triangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0});
    for (const TestMesh& mesh : {TestMesh{}, degenerate}) {
        const KdTree tree = KdTree::build(mesh.view());
        EXPECT_EQ(tree.report().nodes, 1u);
        EXPECT_EQ(tree.report().leaves, 1u);
        EXPECT_EQ(tree.report().empty_leaves, 1u);
        EXPECT_EQ(tree.triangles().size(), 0u);
        EXPECT_EQ(tree.references().size(), 0u);
        EXPECT_TRUE(tree.bounds().empty());
        EXPECT_EQ(tree.report().bytes_per_triangle, 0.0);
    }
}

TEST(KdBuild, SingleTriangle) {
    TestMesh mesh;
    mesh.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}); // flat box: z extent 0
    const KdTree tree = KdTree::build(mesh.view());
    const std::vector<test::LeafInfo> leaves = test::check_structure(tree);
    expect_exact_coverage(mesh, tree, leaves);
    test::expect_report_consistent(tree, 1);
}

void expect_error(const MeshView& mesh, const KdBuildOptions& options, ErrorCode code) {
    try {
        (void)KdTree::build(mesh, options);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
    }
}

TEST(KdBuild, BadMeshesAreErrors) {
    TestMesh mesh = test::random_soup(10, 1);
    TestMesh out_of_range = mesh;
    out_of_range.indices[4] = static_cast<std::uint32_t>(mesh.positions.size() / 3);
    expect_error(out_of_range.view(), {}, ErrorCode::invalid_mesh);
    TestMesh ragged = mesh;
    ragged.indices.pop_back();
    expect_error(ragged.view(), {}, ErrorCode::invalid_mesh);
    TestMesh ragged_positions = mesh;
    ragged_positions.positions.push_back(0.0f);
    expect_error(ragged_positions.view(), {}, ErrorCode::invalid_mesh);
}

TEST(KdBuild, BadOptionsAreErrors) {
    const TestMesh mesh = test::random_soup(10, 1);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto with = [](auto edit) {
        KdBuildOptions o;
        edit(o);
        return o;
    };
    for (const KdBuildOptions& o : {
             with([](KdBuildOptions& o) { o.traversal_cost = -1.0f; }),
             with([&](KdBuildOptions& o) { o.traversal_cost = nan; }),
             with([](KdBuildOptions& o) { o.intersection_cost = 0.0f; }),
             with([](KdBuildOptions& o) { o.intersection_cost = kInfinity; }),
             with([](KdBuildOptions& o) { o.empty_bonus = 0.0f; }),
             with([](KdBuildOptions& o) { o.empty_bonus = 1.5f; }),
             with([&](KdBuildOptions& o) { o.empty_bonus = nan; }),
             with([](KdBuildOptions& o) { o.max_depth = -1; }),
             with([](KdBuildOptions& o) { o.max_references_per_triangle = 0.5f; }),
             with([&](KdBuildOptions& o) { o.max_references_per_triangle = nan; }),
             with([](KdBuildOptions& o) { o.threads = -2; }),
         })
        expect_error(mesh.view(), o, ErrorCode::invalid_argument);
}

} // namespace
} // namespace kdpack
