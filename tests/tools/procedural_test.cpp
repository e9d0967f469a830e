// Procedural meshes: counts, closedness where promised (every edge in exactly two triangles,
// once in each direction, so also consistently oriented), outward normals, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "kdpack/error.hpp"
#include "kdpack_tools/procedural.hpp"

namespace kdpack::tools {
namespace {

/// Closed and consistently oriented: each directed edge occurs once and its reverse once too.
::testing::AssertionResult is_closed(const Mesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e)
            ++directed[{m.indices[3 * t + e], m.indices[3 * t + (e + 1) % 3]}];
    for (const auto& [edge, count] : directed) {
        if (count != 1)
            return ::testing::AssertionFailure()
                   << "edge " << edge.first << "->" << edge.second << " used " << count << " times";
        if (!directed.contains({edge.second, edge.first}))
            return ::testing::AssertionFailure()
                   << "edge " << edge.first << "-" << edge.second << " has one triangle only";
    }
    return ::testing::AssertionSuccess();
}

Vec3 normal_of(const MeshView& v, std::size_t t) {
    return cross(v.corner(t, 1) - v.corner(t, 0), v.corner(t, 2) - v.corner(t, 0));
}

Point3 centroid(const MeshView& v, std::size_t t) {
    return affine(v.corner(t, 0), v.corner(t, 1), v.corner(t, 2), 1.0f / 3, 1.0f / 3);
}

/// Every triangle of a star-shaped closed mesh faces away from `center`.
void expect_outward(const Mesh& m, Point3 center) {
    const MeshView v = m.view();
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        ASSERT_GT(dot(normal_of(v, t), centroid(v, t) - center), 0.0f) << m.name << " tri " << t;
}

TEST(Procedural, IcosphereCountsClosedOutwardOnTheSphere) {
    const Point3 center{1, 2, 3};
    for (int s = 0; s <= 4; ++s) {
        const Mesh m = make_icosphere(s, 2.5f, center);
        const std::size_t four_s = std::size_t{1} << (2 * s);
        EXPECT_EQ(m.triangle_count(), 20 * four_s);
        EXPECT_EQ(m.vertex_count(), 10 * four_s + 2);
        EXPECT_TRUE(is_closed(m)) << "subdivision " << s;
        expect_outward(m, center);
        for (std::uint32_t i = 0; i < m.vertex_count(); ++i)
            EXPECT_NEAR(length(m.view().vertex(i) - center), 2.5f, 1e-5f);
    }
    EXPECT_THROW(make_icosphere(-1), Error);
}

TEST(Procedural, JitteredSphereIsClosedNearItsTargetAndSeeded) {
    for (const std::size_t target : {24u, 100u, 1000u, 20000u, 200000u}) {
        const Mesh m = make_jittered_sphere(target, 7, 3.0f, {-1, 0, 5});
        EXPECT_NEAR(static_cast<double>(m.triangle_count()), static_cast<double>(target),
                    0.1 * static_cast<double>(target) + 8)
            << target;
        EXPECT_TRUE(is_closed(m)) << target;
        expect_outward(m, {-1, 0, 5});
        for (std::uint32_t i = 0; i < m.vertex_count(); ++i)
            ASSERT_NEAR(length(m.view().vertex(i) - Point3{-1, 0, 5}), 3.0f, 1e-5f);
    }
    EXPECT_EQ(make_jittered_sphere(1000, 7).positions, make_jittered_sphere(1000, 7).positions);
    EXPECT_NE(make_jittered_sphere(1000, 7).positions, make_jittered_sphere(1000, 8).positions);
    EXPECT_EQ(make_jittered_sphere(1000, 7, 1, {}, 0).positions,
              make_jittered_sphere(1000, 8, 1, {}, 0).positions); // no jitter: no randomness
    EXPECT_THROW(make_jittered_sphere(100, 1, 1, {}, 0.3f), Error);
}

TEST(Procedural, NeedleFanIsClosedAndMadeOfSlivers) {
    const Mesh m = make_needle_fan(1000, 2.0f, 0.01f, {0, 1, 0});
    EXPECT_EQ(m.triangle_count(), 2000u);
    EXPECT_TRUE(is_closed(m));
    expect_outward(m, {0, 1, 0});
    const MeshView v = m.view();
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const float base = length(v.corner(t, 2) - v.corner(t, 1));
        const float side = length(v.corner(t, 1) - v.corner(t, 0));
        ASSERT_GT(side / base, 1000.0f) << "triangle " << t << " is not a sliver";
    }
    EXPECT_THROW(make_needle_fan(2), Error);
}

TEST(Procedural, RandomSoupStaysInItsBoxAndIsSeeded) {
    const Box3 box{{-5, 0, 2}, {5, 1, 3}};
    const Mesh m = make_random_soup(5000, 42, box, 0.02f);
    EXPECT_EQ(m.triangle_count(), 5000u);
    EXPECT_EQ(m.vertex_count(), 15000u);
    for (std::uint32_t i = 0; i < m.vertex_count(); ++i)
        ASSERT_TRUE(box.contains(m.view().vertex(i)));
    const Box3 b = m.bounds();
    EXPECT_LT(b.lo.x, -4.5f); // spread over the whole box, not one corner
    EXPECT_GT(b.hi.x, 4.5f);
    EXPECT_EQ(make_random_soup(100, 42, box).positions, make_random_soup(100, 42, box).positions);
    EXPECT_NE(make_random_soup(100, 42, box).positions, make_random_soup(100, 43, box).positions);
}

TEST(Procedural, GridHasExactIntegerVerticesAndFacesUp) {
    const Mesh m = make_grid(10);
    EXPECT_EQ(m.triangle_count(), 200u);
    EXPECT_EQ(m.vertex_count(), 121u);
    for (const float c : m.positions)
        EXPECT_EQ(c, std::round(c));
    EXPECT_EQ(m.bounds(), (Box3{{0, 0, 0}, {10, 0, 10}}));
    const MeshView v = m.view();
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        EXPECT_EQ(normal_of(v, t), (Vec3{0, 1, 0})) << t;
}

TEST(Procedural, TerrainIsAnUpFacingHeightfield) {
    const Mesh m = make_terrain(64);
    EXPECT_EQ(m.triangle_count(), 2u * 64 * 64);
    EXPECT_EQ(m.vertex_count(), 65u * 65);
    const Box3 b = m.bounds();
    EXPECT_EQ(b.lo.x, -1.0f);
    EXPECT_EQ(b.hi.z, 1.0f);
    EXPECT_GE(b.lo.y, 0.0f);
    EXPECT_LE(b.hi.y, 0.26f);
    EXPECT_GT(b.hi.y - b.lo.y, 0.1f); // hills, not a plane
    const MeshView v = m.view();
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        ASSERT_GT(normal_of(v, t).y, 0.0f) << t;
}

TEST(Procedural, DefaultSceneIsLargeEnclosedAndDeterministic) {
    const Mesh scene = default_scene();
    EXPECT_EQ(scene.name, "default");
    EXPECT_GE(scene.triangle_count(), 500000u);
    const Box3 b = scene.bounds();
    EXPECT_EQ(b, (Box3{{-10.5f, -0.5f, -10.5f}, {10.5f, 8.0f, 10.5f}})); // the room encloses all
    for (const std::uint32_t i : scene.indices)
        ASSERT_LT(i, scene.vertex_count());
    EXPECT_EQ(default_scene().positions, scene.positions);
}

} // namespace
} // namespace kdpack::tools
