// Scenes with sphere geometries (SceneGeometry::spheres, Embree's sphere points), alone and
// mixed with triangle meshes: every query form (single rays, packets of 4/8/16 on every ISA,
// groups coherent and incoherent, streams; closest and any hit; projection and watertight
// triangle tests) against brute force over every primitive (first_surface_hit for spheres,
// the triangle reference for triangles): hit or miss, t, geom_id, prim_id, u = v = 0 and
// Ng = hit point - centre on spheres; geometry masks; rays starting inside spheres (the far
// side is hit); bad input: invalid spheres, a geometry with both kinds, empty sphere sets,
// mask 0, saving.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack/triangle_accel.hpp"
#include "query_forms.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::all_answers;
using test::Answers;
using test::BruteForce;
using test::Expected;
using test::TestMesh;

/// `count` random spheres with centres in the unit cube and radii in [r0, r1].
std::vector<Sphere> random_spheres(std::size_t count, float r0, float r1, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Sphere> out;
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 c{unit(rng), unit(rng), unit(rng)};
        out.push_back({c, r0 + (r1 - r0) * unit(rng)});
    }
    return out;
}

/// A list of geometries, each a mesh or a sphere set, and brute force over every primitive.
struct Geometries {
    std::vector<TestMesh> meshes;             ///< per geometry (empty for a sphere set)
    std::vector<std::vector<Sphere>> spheres; ///< per geometry (empty for a mesh)
    std::vector<BruteForce> brute;            ///< per geometry, over its mesh

    void add_mesh(TestMesh mesh) {
        meshes.push_back(std::move(mesh));
        spheres.emplace_back();
        brute.emplace_back(meshes.back().view());
    }
    void add_spheres(std::vector<Sphere> set) {
        meshes.emplace_back();
        spheres.push_back(std::move(set));
        brute.emplace_back(MeshView{});
    }
    std::vector<SceneGeometry> list(std::span<const std::uint32_t> masks = {}) const {
        std::vector<SceneGeometry> out;
        for (std::size_t g = 0; g < meshes.size(); ++g)
            out.push_back(
                {meshes[g].view(), g < masks.size() ? masks[g] : 0xffffffffu, spheres[g]});
        return out;
    }
    bool is_sphere_set(std::uint32_t g) const { return !spheres[g].empty(); }
};

/// Brute force over the primitives of every geometry a ray's mask admits.
std::vector<Expected> brute_force(const Geometries& scene, std::span<const Ray> rays,
                                  std::span<const SceneGeometry> list, bool masked) {
    std::vector<Expected> out(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        Expected& e = out[i];
        for (std::uint32_t g = 0; g < list.size(); ++g) {
            if (masked && (rays[i].mask & list[g].mask) == 0) continue;
            if (scene.is_sphere_set(g)) {
                for (std::uint32_t s = 0; s < scene.spheres[g].size(); ++s) {
                    const float t = first_surface_hit(scene.spheres[g][s], rays[i]);
                    if (t == kInfinity) continue;
                    e.any = true;
                    if (t < e.hit.t) e.hit = {t, 0.0f, 0.0f, s, g, {}};
                }
                continue;
            }
            const Hit h = scene.brute[g].closest(rays[i]);
            e.any = e.any || scene.brute[g].any(rays[i]);
            if (h.valid() && h.t < e.hit.t) {
                e.hit = h;
                e.hit.geom = g;
            }
        }
    }
    return out;
}

/// Whether `got`'s primitive is hit by `ray` within `tol` of got.t: a tie with the expected one.
bool hit_near(const Geometries& scene, const Ray& ray, const Hit& got, float tol) {
    if (scene.is_sphere_set(got.geom))
        return got.prim < scene.spheres[got.geom].size() &&
               std::fabs(first_surface_hit(scene.spheres[got.geom][got.prim], ray) - got.t) <= tol;
    const PrecomputedTriangle* own = scene.brute[got.geom].find(got.prim);
    Hit own_hit;
    return own != nullptr && intersect(*own, ray, own_hit) && std::fabs(own_hit.t - got.t) <= tol;
}

/// Whether `got` reports the normal of its primitive: a triangle's as the geometry tests
/// check it (its reconstruction), a sphere's hit point - centre, u = v = 0.
bool normal_ok(const Geometries& scene, const Ray& ray, const Hit& got) {
    if (!scene.is_sphere_set(got.geom)) {
        const MeshView view = scene.meshes[got.geom].view();
        const auto terms = precompute_triangle(view.corner(got.prim, 0), view.corner(got.prim, 1),
                                               view.corner(got.prim, 2), 0);
        return terms && got.Ng == geometric_normal(*terms, normal_k(view.corner(got.prim, 0),
                                                                    view.corner(got.prim, 1),
                                                                    view.corner(got.prim, 2)));
    }
    const Sphere& s = scene.spheres[got.geom][got.prim];
    const Vec3 offset = ray.origin - s.center, step = got.t * ray.direction;
    const Vec3 want = offset + step;
    const float tol = 1e-5f * (length(offset) + length(step));
    return got.u == 0.0f && got.v == 0.0f && length(got.Ng - want) <= tol &&
           std::fabs(length(got.Ng) - s.radius) <= 1e-4f * s.radius + tol;
}

/// Random rays from inside the unit cube (many start inside a sphere) and camera tiles, with
/// the ray masks `ray_masks` in turn.
std::vector<Ray> test_rays(std::span<const std::uint32_t> ray_masks) {
    std::vector<Ray> rays = test::random_rays({{0, 0, 0}, {1, 1, 1}}, 1500, 41);
    const std::vector<Ray> camera =
        test::camera_rays({0.4f, 0.6f, -2.0f}, {0.5f, 0.5f, 0.5f}, 8, 8, 4);
    rays.insert(rays.end(), camera.begin(), camera.end());
    for (std::size_t i = 0; i < rays.size(); ++i)
        rays[i].mask = ray_masks[i % ray_masks.size()];
    return rays;
}

/// Every ISA, both triangle tests: every query form against brute force. Returns the number
/// of sphere hits of the single-ray form (the same on every scene).
std::size_t expect_all_forms(const Geometries& scene, std::span<const SceneGeometry> list,
                             bool masked, std::span<const Ray> rays, const std::string& label) {
    const std::vector<Expected> expected = brute_force(scene, rays, list, masked);
    std::size_t sphere_hits = 0;
    for (const Expected& e : expected)
        sphere_hits += e.hit.valid() && scene.is_sphere_set(e.hit.geom);
    const auto near = [&](const Ray& ray, const Hit& got, float tol) {
        return hit_near(scene, ray, got, tol);
    };
    const auto normal = [&](const Ray& ray, const Hit& got) { return normal_ok(scene, ray, got); };
    test::for_every_form(list, rays, label, [&](const Answers& answers, const std::string& where) {
        EXPECT_GT(
            test::expect_brute_force(list, masked, rays, expected, answers, where, near, normal),
            rays.size() / 8)
            << where << ", " << answers.form;
    });
    return sphere_hits;
}

Geometries spheres_only() {
    Geometries scene;
    scene.add_spheres(random_spheres(300, 0.01f, 0.08f, 51));
    return scene;
}

/// A soup, spheres, an icosphere mesh and larger spheres that overlap the others.
Geometries mixed() {
    Geometries scene;
    scene.add_mesh(test::random_soup(300, 52));
    scene.add_spheres(random_spheres(200, 0.01f, 0.05f, 53));
    TestMesh ball = test::icosphere(2);
    for (float& p : ball.positions)
        p = 0.5f + 0.3f * p;
    scene.add_mesh(std::move(ball));
    scene.add_spheres(random_spheres(40, 0.05f, 0.15f, 54));
    return scene;
}

TEST(SphereScenes, SpheresOnlyEveryQueryAgreesWithBruteForce) {
    const Geometries scene = spheres_only();
    const std::uint32_t ray_masks[] = {0xffffffffu};
    const std::vector<Ray> rays = test_rays(ray_masks);
    const std::vector<SceneGeometry> list = scene.list();
    EXPECT_GT(expect_all_forms(scene, list, false, rays, "spheres only"), rays.size() / 4);
    const Scene built(list);
    EXPECT_EQ(built.report().spheres.input, 300u);
    EXPECT_EQ(built.report().spheres.kept, 300u);
    EXPECT_EQ(built.report().triangles.input, 0u);
    EXPECT_GT(built.report().leaves, 1u);
}

TEST(SphereScenes, MeshesAndSpheresEveryQueryAgreesWithBruteForce) {
    const Geometries scene = mixed();
    const std::uint32_t ray_masks[] = {0xffffffffu};
    const std::vector<Ray> rays = test_rays(ray_masks);
    EXPECT_GT(expect_all_forms(scene, scene.list(), false, rays, "mixed"), rays.size() / 8);
}

TEST(SphereScenes, MasksCullSphereGeometries) {
    const Geometries scene = mixed();
    const std::uint32_t masks[] = {1u, 2u, 4u, 8u};
    const std::uint32_t ray_masks[] = {0xffffffffu, 1u, 2u, 4u, 8u, 3u, 10u, 0u, 16u};
    const std::vector<Ray> rays = test_rays(ray_masks);
    expect_all_forms(scene, scene.list(masks), true, rays, "masks 1, 2, 4, 8");
}

TEST(SphereScenes, ARayStartingInsideHitsTheFarSideAndTminSkipsTheOrigin) {
    const std::vector<Sphere> one = {{{0, 0, 0}, 2.0f}};
    const std::vector<SceneGeometry> list = {{MeshView{}, 0xffffffffu, one}};
    const Scene scene(list);
    Ray inside = Ray::half_line({0, 0, 0}, {1, 0, 0});
    Hit hit;
    ASSERT_TRUE(scene.intersect(inside, hit));
    EXPECT_FLOAT_EQ(hit.t, 2.0f);
    EXPECT_EQ(hit.Ng, (Vec3{2, 0, 0}));
    EXPECT_EQ(hit.prim, 0u);
    EXPECT_EQ(hit.geom, 0u);
    // From the surface outwards, tmin past the origin's rounding: no self-hit.
    Ray leaving = Ray::half_line({0, 2.0f, 0}, {0, 1, 0});
    leaving.tmin = 1e-4f;
    EXPECT_FALSE(scene.occluded(leaving));
    // From the surface inwards: the far side.
    Ray entering = Ray::half_line({0, 2.0f, 0}, {0, -1, 0});
    entering.tmin = 1e-4f;
    ASSERT_TRUE(scene.intersect(entering, hit));
    EXPECT_FLOAT_EQ(hit.t, 4.0f);
    EXPECT_EQ(hit.Ng, (Vec3{0, -2, 0}));
}

TEST(SphereScenes, InvalidSpheresAreSkippedAndCountedOrStrictErrors) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Sphere> set = {
        {{nan, 0, 0}, 1.0f},    {{0, 0, 0}, -1.0f},        {{0, 0, 0}, 0.0f},  {{0, 0, 0}, nan},
        {{0, 0, 0}, kInfinity}, {{0, 0, kInfinity}, 1.0f}, {{0, 0, 0}, 1e30f}, {{5, 0, 0}, 1.0f}};
    const std::vector<SceneGeometry> list = {{MeshView{}, 0xffffffffu, set}};
    const Scene scene(list);
    EXPECT_EQ(scene.report().spheres.input, 8u);
    EXPECT_EQ(scene.report().spheres.kept, 1u);
    EXPECT_EQ(scene.report().spheres.invalid, 7u);
    Ray ray = Ray::line({-10, 0, 0}, {1, 0, 0});
    Hit hit;
    ASSERT_TRUE(scene.intersect(ray, hit));
    EXPECT_EQ(hit.prim, 7u); // its index in the caller's list, not among the kept ones
    EXPECT_FLOAT_EQ(hit.t, 14.0f);

    SceneOptions strict;
    strict.strict = true;
    std::string message;
    EXPECT_EQ(test::error_code_of([&] { Scene s(list, strict); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("sphere 0"), std::string::npos) << message;
    TestMesh tri;
    tri.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const std::vector<Sphere> negative = {{{0, 0, 0}, 1.0f}, {{0, 0, 0}, -2.0f}};
    const std::vector<SceneGeometry> two = {{tri.view()}, {MeshView{}, 0xffffffffu, negative}};
    EXPECT_EQ(test::error_code_of([&] { Scene s(two, strict); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("geometry 1: sphere 1"), std::string::npos) << message;
}

TEST(SphereScenes, AGeometryIsAMeshOrSpheresNotBoth) {
    TestMesh tri;
    tri.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const std::vector<Sphere> set = {{{0, 0, 0}, 1.0f}};
    const std::vector<SceneGeometry> list = {{MeshView{}, 0xffffffffu, set},
                                             {tri.view(), 0xffffffffu, set}};
    std::string message;
    EXPECT_EQ(test::error_code_of([&] { Scene s(list); }, &message), ErrorCode::invalid_argument);
    EXPECT_NE(message.find("geometry 1: has both a mesh and spheres"), std::string::npos)
        << message;
}

TEST(SphereScenes, EmptySetsAndMaskZeroAreGeometriesNeverHit) {
    const std::vector<Sphere> near = {{{0, 0, 1}, 0.5f}}, far = {{{0, 0, 3}, 0.5f}};
    // geometry 0 has no sphere, geometry 1 has mask 0 (Embree: no ray hits it), 2 is hit.
    const std::vector<SceneGeometry> list = {
        {MeshView{}, 0xffffffffu, {}}, {MeshView{}, 0u, near}, {MeshView{}, 0xffffffffu, far}};
    const Scene scene(list);
    std::vector<Ray> rays(64, Ray::half_line({0, 0, -2}, {0, 0, 1}));
    for (std::size_t i = 0; i < rays.size(); ++i)
        rays[i].mask = 0xffffffffu >> (i % 32); // never 0
    for (const Answers& answers : all_answers(scene, rays))
        for (std::size_t i = 0; i < rays.size(); ++i) {
            ASSERT_TRUE(answers.occluded[i]) << answers.form << ", ray " << i;
            const Hit& hit = answers.hits[i];
            ASSERT_TRUE(hit.geom == 2u && hit.prim == 0u && hit.t == 4.5f)
                << answers.form << ", ray " << i << ": geom " << hit.geom << " t " << hit.t;
        }
}

TEST(SphereScenes, BoundsIncludeTheSpheresAndSavingIsRefused) {
    const std::vector<Sphere> set = {{{1, 2, 3}, 0.5f}, {{-1, 0, 0}, 2.0f}};
    const std::vector<SceneGeometry> list = {{MeshView{}, 0xffffffffu, set}};
    const Scene scene(list);
    const Box3 box = scene.bounds();
    EXPECT_LE(box.lo.x, -3.0f);
    EXPECT_LE(box.lo.y, -2.0f);
    EXPECT_GE(box.hi.z, 3.5f);
    EXPECT_GE(box.hi.y, 2.5f);
    std::string message;
    EXPECT_EQ(test::error_code_of([&] { scene.save("/tmp/never_written"); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("spheres"), std::string::npos) << message;
}

} // namespace
} // namespace kdpack
