// Single-ray kd-tree traversal against the exhaustive reference: procedural scenes with
// 100k mixed rays each, plus the edge cases (rays in split planes, axis-parallel rays through
// vertices, rays starting on planes, windows, bad rays, empty trees, statistics).
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "kd_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;
using test::TestMesh;

constexpr std::size_t kRaysPerScene = 100000;

void expect_scene_matches(const TestMesh& mesh, std::size_t ray_count, std::uint32_t seed) {
    SCOPED_TRACE(mesh.name);
    const KdTree tree = KdTree::build(mesh.view());
    const BruteForce reference(mesh.view());
    const std::vector<Ray> rays = test::random_rays(tree.bounds(), ray_count, seed);
    const std::size_t hits = test::expect_matches_brute_force(tree, reference, rays, mesh.name);
    EXPECT_GT(hits, ray_count / 20) << "too few hits for a meaningful comparison";
}

TEST(KdTraverse, RandomSoupMatchesBruteForce) {
    expect_scene_matches(test::random_soup(20000, 21), kRaysPerScene, 1);
}
TEST(KdTraverse, IcosphereMatchesBruteForce) {
    expect_scene_matches(test::icosphere(5), kRaysPerScene, 2); // 20480 triangles
}
TEST(KdTraverse, CubeGridMatchesBruteForce) {
    expect_scene_matches(test::cube_grid(10), kRaysPerScene, 3); // 12000 triangles
}
TEST(KdTraverse, FlatSceneMatchesBruteForce) {
    expect_scene_matches(test::flat_soup(1000, 4), kRaysPerScene / 4, 4);
}
TEST(KdTraverse, SliversMatchBruteForce) {
    expect_scene_matches(test::sliver_soup(3000, 5), kRaysPerScene / 4, 5);
}

/// Rays lying exactly in split planes of the tree (direction 0 along the split axis),
/// starting on them, and axis-parallel rays aimed exactly at vertices and edges.
std::vector<Ray> plane_and_vertex_rays(const KdTree& tree, const MeshView& mesh, std::size_t count,
                                       std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::pair<int, float>> splits;
    for (const KdNode& node : tree.nodes())
        if (!node.is_leaf()) splits.emplace_back(node.axis(), node.split());
    const Box3 box = tree.bounds();
    const Vec3 diag = box.diagonal();
    const auto inside = [&] {
        return box.lo + Vec3{diag.x * unit(rng), diag.y * unit(rng), diag.z * unit(rng)};
    };
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < count; ++i) {
        Ray ray;
        const auto [axis, split] = splits[rng() % splits.size()];
        switch (i % 4) {
        case 0: { // in the plane, random in-plane direction, from inside or outside
            ray.origin = inside();
            ray.origin[axis] = split;
            Vec3 d = test::random_direction(rng);
            d[axis] = 0.0f;
            ray.direction = d;
            if (i % 8 == 0) ray = Ray::line(ray.origin, ray.direction);
            break;
        }
        case 1: { // in the plane and axis-parallel
            ray.origin = inside();
            ray.origin[axis] = split;
            Vec3 d{};
            d[(axis + 1 + static_cast<int>(i / 4 % 2)) % 3] = unit(rng) < 0.5f ? -1.0f : 1.0f;
            ray.direction = d;
            break;
        }
        case 2: { // starting exactly on a split plane, crossing it
            ray.origin = inside();
            ray.origin[axis] = split;
            ray.direction = test::random_direction(rng);
            if (i % 8 == 2) ray.tmin = -kInfinity;
            break;
        }
        default: { // axis-parallel, exactly through a vertex
            // (Not through rounded edge midpoints: a point 1 ulp off an edge may or may not
            // count as a hit for the precomputed test, and the tree only tests the triangle
            // in the cells it actually overlaps; see docs/kdtree.md, "Robustness".)
            const std::uint32_t tri = rng() % mesh.triangle_count();
            const Point3 target = mesh.corner(tri, static_cast<int>(rng() % 3));
            const int along = static_cast<int>(rng() % 3);
            ray.origin = target;
            ray.origin[along] = box.lo[along] - 1.0f;
            Vec3 d{};
            d[along] = 1.0f;
            ray.direction = d;
            break;
        }
        }
        rays.push_back(ray);
    }
    return rays;
}

TEST(KdTraverse, RaysInSplitPlanesAndThroughVertices) {
    for (const TestMesh& mesh : {test::cube_grid(6), test::random_soup(5000, 9), test::icosphere(4),
                                 test::flat_soup(1000, 3)}) {
        SCOPED_TRACE(mesh.name);
        const KdTree tree = KdTree::build(mesh.view());
        const BruteForce reference(mesh.view());
        const std::vector<Ray> rays = plane_and_vertex_rays(tree, mesh.view(), 20000, 17);
        const std::size_t hits = test::expect_matches_brute_force(tree, reference, rays, mesh.name);
        EXPECT_GT(hits, 1000u);
    }
}

TEST(KdTraverse, InPlaneRayHitsTriangleTouchingThePlaneFromAbove) {
    // Two triangles touching x = 0 from either side along an edge lying in the plane: a split
    // at x = 0 puts each on one side only; a ray running in that plane must still find both
    // edges, the nearer first.
    TestMesh mesh;
    mesh.add_triangle({0, 1, 0}, {0, 1, 1}, {-1, 1, 0.5f}); // below side, edge in x = 0
    mesh.add_triangle({0, 3, 0}, {0, 3, 1}, {1, 3, 0.5f});  // above side, edge in x = 0
    for (int i = 0; i < 40; ++i) {                          // padding so that x = 0 gets split
        const float y = 1.5f + 0.01f * i;
        mesh.add_triangle({-1, y, 0}, {-0.5f, y, 1}, {-1, y, 1});
        mesh.add_triangle({1, y + 1.0f, 0}, {0.5f, y + 1.0f, 1}, {1, y + 1.0f, 1});
    }
    const KdTree tree = KdTree::build(mesh.view());
    bool splits_x0 = false;
    for (const KdNode& node : tree.nodes())
        if (!node.is_leaf() && node.axis() == 0 && node.split() == 0.0f) splits_x0 = true;
    ASSERT_TRUE(splits_x0) << "scene did not produce the split this test is about";
    Ray ray = Ray::half_line({0, 0, 0.5f}, {0, 1, 0});
    Hit hit;
    ASSERT_TRUE(tree.intersect(ray, hit));
    EXPECT_EQ(hit.prim, 0u);
    EXPECT_FLOAT_EQ(hit.t, 1.0f);
    Ray from_between = Ray::half_line({0, 2, 0.5f}, {0, 1, 0});
    ASSERT_TRUE(tree.intersect(from_between, hit));
    EXPECT_EQ(hit.prim, 1u);
    EXPECT_FLOAT_EQ(hit.t, 1.0f);
    EXPECT_TRUE(tree.occluded(Ray::half_line({0, 2, 0.5f}, {0, -1, 0})));
}

TEST(KdTraverse, WindowsAndTmaxUpdate) {
    const TestMesh mesh = test::icosphere(3);
    const KdTree tree = KdTree::build(mesh.view());
    // From the centre every ray hits the unit sphere near t = 1 (the mesh is inscribed).
    Ray ray = Ray::half_line({0, 0, 0}, {0.3f, 0.4f, 0.5f});
    Hit hit;
    ASSERT_TRUE(tree.intersect(ray, hit));
    EXPECT_EQ(ray.tmax, hit.t);
    EXPECT_GT(hit.t, 1.2f);
    EXPECT_LT(hit.t, 1.5f);
    // tmax is inclusive: tracing again with tmax = t finds the same hit.
    Ray again = ray;
    Hit hit2;
    ASSERT_TRUE(tree.intersect(again, hit2));
    EXPECT_EQ(hit2.t, hit.t);
    EXPECT_EQ(hit2.prim, hit.prim);
    // A window ending just before the hit misses, and leaves ray and hit untouched.
    Ray shorter = ray;
    shorter.tmax = std::nextafter(hit.t, 0.0f);
    Hit untouched{1.0f, 0.25f, 0.25f, 42u};
    EXPECT_FALSE(tree.intersect(shorter, untouched));
    EXPECT_EQ(untouched.prim, 42u);
    EXPECT_EQ(shorter.tmax, std::nextafter(hit.t, 0.0f));
    EXPECT_FALSE(tree.occluded(shorter));
    // A line through the centre hits the far side too: tmin = -inf finds the nearer of the
    // two at negative t.
    Ray line = Ray::line({0, 0, 0.2f}, {0, 0, 1});
    ASSERT_TRUE(tree.intersect(line, hit));
    EXPECT_LT(hit.t, 0.0f);
    EXPECT_NEAR(hit.t, -1.2f, 0.05f);
}

TEST(KdTraverse, BadRaysMiss) {
    const TestMesh mesh = test::icosphere(2);
    const KdTree tree = KdTree::build(mesh.view());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const Ray bad[] = {
        Ray::half_line({nan, 0, 0}, {1, 0, 0}), Ray::half_line({0, 0, kInfinity}, {1, 0, 0}),
        Ray::half_line({0, 0, 0}, {nan, 0, 0}), Ray::half_line({0, 0, 0}, {kInfinity, 0, 0}),
        Ray::half_line({0, 0, 0}, {0, 0, 0}),   Ray::half_line({0, 0, 0}, {-0.0f, 0, 0}),
        Ray{{0, 0, 0}, {1, 0, 0}, nan, 10.0f},  Ray{{0, 0, 0}, {1, 0, 0}, 0.0f, nan},
        Ray{{0, 0, 0}, {1, 0, 0}, 5.0f, 1.0f},
    };
    for (const Ray& r : bad) {
        Ray ray = r;
        Hit hit{3.0f, 0.1f, 0.2f, 7u};
        EXPECT_FALSE(tree.intersect(ray, hit));
        EXPECT_EQ(hit.prim, 7u);
        EXPECT_FALSE(tree.occluded(r));
    }
    // A denormal direction component behaves like zero (1/d overflows), not like NaN.
    Ray tiny = Ray::half_line({0, 0, 0}, {1e-40f, 1.0f, 0});
    Hit hit;
    EXPECT_TRUE(tree.intersect(tiny, hit));
    EXPECT_TRUE(std::isfinite(hit.t));
}

TEST(KdTraverse, EmptyTreesMiss) {
    const KdTree empty;
    TestMesh degenerate;
    degenerate.add_triangle({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
    const KdTree all_degenerate = KdTree::build(degenerate.view());
    for (const KdTree* tree : {&empty, &all_degenerate}) {
        Ray ray = Ray::line({0.5f, 0.5f, 0.5f}, {1, 1, 1});
        Hit hit;
        EXPECT_FALSE(tree->intersect(ray, hit));
        EXPECT_FALSE(tree->occluded(ray));
        TraversalStats stats;
        EXPECT_FALSE(tree->intersect(ray, hit, stats));
        EXPECT_EQ(stats.triangle_tests, 0u);
        EXPECT_EQ(stats.packets, 0u);
    }
}

// The counting traversal finds what the plain one finds and counts a ray as a packet of one:
// every visited node is one lane step, every triangle test one lane test.
TEST(KdTraverse, StatisticsCountTheWalkOfARay) {
    const TestMesh mesh = test::random_soup(2000, 3);
    const KdTree tree = KdTree::build(mesh.view());
    TraversalStats stats;
    Ray ray = Ray::half_line({-1, 0.5f, 0.5f}, {1, 0, 0});
    Hit with_stats, without;
    Ray copy = ray;
    const bool hit = tree.intersect(ray, with_stats, stats);
    ASSERT_TRUE(hit);
    EXPECT_TRUE(tree.intersect(copy, without));
    EXPECT_EQ(with_stats.prim, without.prim);
    EXPECT_EQ(stats.rays, 1u);
    EXPECT_EQ(stats.packets, 1u);
    EXPECT_GT(stats.inner_steps, 0u);
    EXPECT_GT(stats.leaves, 0u);
    EXPECT_GT(stats.triangle_tests, 0u);
    EXPECT_EQ(stats.lane_triangle_tests, stats.triangle_tests);
    EXPECT_EQ(stats.active_lane_steps, stats.inner_steps + stats.leaves);

    // Occlusion stops at the first hit: never more work than the closest hit. A second ray
    // adds to the same counters.
    TraversalStats shadow;
    EXPECT_TRUE(tree.occluded(Ray::half_line({-1, 0.5f, 0.5f}, {1, 0, 0}), shadow));
    EXPECT_LE(shadow.inner_steps, stats.inner_steps);
    EXPECT_LE(shadow.triangle_tests, stats.triangle_tests);
    const TraversalStats once = stats;
    Ray again = Ray::half_line({-1, 0.5f, 0.5f}, {1, 0, 0});
    tree.intersect(again, with_stats, stats);
    EXPECT_EQ(stats.rays, 2 * once.rays);
    EXPECT_EQ(stats.inner_steps, 2 * once.inner_steps);

    // A zero direction is not a ray (as for packets); a NaN origin is one that enters nothing.
    TraversalStats bad;
    tree.occluded(Ray::half_line({0, 0, 0}, {0, 0, 0}), bad);
    EXPECT_EQ(bad.rays, 0u);
    tree.occluded(Ray::half_line({std::nanf(""), 0, 0}, {1, 0, 0}), bad);
    EXPECT_EQ(bad.rays, 1u);
    EXPECT_EQ(bad.packets, 0u);
}

} // namespace
} // namespace kdpack
