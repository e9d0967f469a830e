// The watertight mode (SceneOptions::watertight) through the Scene: every query form on every
// ISA (query_every_form) must give exactly the closest hit of brute force over the scalar
// watertight reference (kdpack/triangle_watertight.hpp), and the tree's watertight leaf
// blocks must hold the projection blocks' triangles lane for lane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/triangle_watertight.hpp"
#include "scene_queries.hpp"
#include "scene_state.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

// `n` random triangles of random size (down to slivers) in the cube [offset, offset + 4]^3.
Soup random_soup(std::size_t n, float offset, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(0.0f, 4.0f), size(-1.0f, 1.0f);
    std::uniform_int_distribution<int> scale(0, 3);
    Soup s;
    for (std::size_t i = 0; i < n; ++i) {
        const Point3 a{offset + pos(rng), offset + pos(rng), offset + pos(rng)};
        const float r = scale(rng) == 0 ? 0.02f : 0.6f; // a quarter are small
        const auto near_a = [&] { return a + Vec3{r * size(rng), r * size(rng), r * size(rng)}; };
        s.add(a, near_a(), near_a());
    }
    return s;
}

// Random rays through the soup's cube: origins around it, directions at random, some aimed at
// vertices (shared by no other triangle here, but on the tree's split planes).
std::vector<Ray> random_rays(const Soup& soup, std::size_t n, float offset, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-1.0f, 5.0f), dir(-1.0f, 1.0f);
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < n; ++i) {
        const Point3 origin{offset + pos(rng), offset + pos(rng), offset + pos(rng)};
        if (i % 4 == 3) {
            const std::size_t v =
                std::uniform_int_distribution<std::size_t>(0, soup.positions.size() / 3 - 1)(rng);
            rays.push_back(Ray::half_line(origin, soup.view().vertex(v) - origin));
        } else {
            rays.push_back(Ray::half_line(origin, {dir(rng), dir(rng), dir(rng)}));
        }
    }
    return rays;
}

// The closest hit of the scalar watertight reference over the triangles the Scene keeps.
Hit brute_force(const std::vector<WatertightTriangle>& tris, const Ray& ray) {
    const WatertightRay w = prepare_watertight(ray);
    Hit hit;
    for (const WatertightTriangle& t : tris)
        intersect(t, w, hit);
    return hit;
}

std::vector<WatertightTriangle> kept_triangles(const Soup& soup) {
    std::vector<WatertightTriangle> out;
    const MeshView view = soup.view();
    for (const PrecomputedTriangle& t : precompute_mesh(view, nullptr))
        out.push_back(make_watertight_triangle(view.corner(t.prim, 0), view.corner(t.prim, 1),
                                               view.corner(t.prim, 2), t.prim));
    return out;
}

void expect_reference_hits(const Soup& soup, const std::vector<Ray>& rays,
                           const std::string& label) {
    const std::vector<WatertightTriangle> tris = kept_triangles(soup);
    SceneOptions options;
    options.watertight = true;
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(soup.view(), isa, options);
        ASSERT_TRUE(scene.watertight());
        const std::string where = label + ", " + std::string(isa_name(isa));
        const std::vector<QueryResult> results = query_every_form(scene, rays, where);
        std::size_t hits = 0;
        for (std::size_t r = 0; r < rays.size(); ++r) {
            const Hit expected = brute_force(tris, rays[r]);
            hits += expected.valid() ? 1 : 0;
            ASSERT_EQ(results[r].hit, expected.valid()) << where << " ray " << r;
            if (!expected.valid()) continue;
            const Hit& got = results[r].closest;
            EXPECT_TRUE(same_bits(got.t, expected.t))
                << where << " ray " << r << ": t " << got.t << " vs " << expected.t;
            // Of triangles hit at the same t either may be reported: the reported one must be
            // hit there by the reference, with the same barycentrics.
            Hit check;
            const auto tri =
                std::find_if(tris.begin(), tris.end(),
                             [&](const WatertightTriangle& t) { return t.prim == got.prim; });
            ASSERT_NE(tri, tris.end()) << where << " ray " << r;
            ASSERT_TRUE(intersect(*tri, prepare_watertight(rays[r]), check))
                << where << " ray " << r;
            EXPECT_TRUE(same_bits(check.t, got.t) && same_bits(check.u, got.u) &&
                        same_bits(check.v, got.v))
                << where << " ray " << r << ": prim " << got.prim;
        }
        EXPECT_GT(hits, rays.size() / 4) << where << ": too few hits to mean anything";
    }
}

TEST(WatertightScene, RandomSoupsMatchTheScalarReference) {
    for (float offset : {0.0f, 1e3f, 1e5f}) {
        const Soup soup = random_soup(400, offset, 11);
        expect_reference_hits(soup, random_rays(soup, 1500, offset, 12),
                              "offset " + std::to_string(offset));
    }
}

TEST(WatertightScene, WatertightTrianglesMirrorTheProjectionTriangles) {
    const Soup soup = random_soup(300, 0.0f, 5);
    SceneOptions options;
    options.watertight = true;
    const Scene fast(soup.view());
    const Scene tight(soup.view(), options);
    EXPECT_FALSE(fast.watertight());
    EXPECT_TRUE(kdpack::detail::scene_tree(fast).watertight_triangles().empty());
    EXPECT_EQ(fast.report().watertight_bytes, 0u);

    const KdTree& tree = kdpack::detail::scene_tree(tight);
    const auto triangles = tree.triangles();
    const auto watertight = tree.watertight_triangles();
    ASSERT_EQ(watertight.size(), triangles.size());
    const MeshView view = soup.view();
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const WatertightTriangle& t = watertight[i];
        ASSERT_EQ(t.prim, triangles[i].terms.prim) << "triangle " << i;
        EXPECT_EQ(t.a, view.corner(t.prim, 0));
        EXPECT_EQ(t.b, view.corner(t.prim, 1));
        EXPECT_EQ(t.c, view.corner(t.prim, 2));
        // The plane of the precomputed terms, which triangle_plane computes the same.
        const PrecomputedTriangle& terms = triangles[i].terms;
        const std::optional<TrianglePlane> plane = triangle_plane(t.a, t.b, t.c);
        ASSERT_TRUE(plane) << "triangle " << i;
        for (const TrianglePlane& p : {t.plane, *plane}) {
            EXPECT_TRUE(same_bits(p.n_u, terms.n_u) && same_bits(p.n_v, terms.n_v) &&
                        same_bits(p.n_d, terms.n_d) && p.k == terms.k)
                << "triangle " << i;
        }
    }
    // Same tree, plus the watertight triangles in the byte count.
    const KdBuildReport& r = tight.report();
    EXPECT_EQ(r.nodes, fast.report().nodes);
    EXPECT_EQ(r.watertight_bytes, watertight.size() * sizeof(WatertightTriangle));
    EXPECT_EQ(r.bytes, fast.report().bytes + r.watertight_bytes);
    EXPECT_EQ(r.bytes, r.node_bytes + r.triangle_bytes + r.reference_bytes + r.watertight_bytes);
}

} // namespace
