// The bad-input table of docs/robustness.md, one test per row: bad meshes are a
// kdpack::Error at the Scene constructor (or skipped and counted, where documented), bad
// rays are a miss on every query form, and no case crashes, hangs or reports a NaN.
// Every ray check goes through query_every_form (single rays, 4/8/16 packets, streams) and
// every scene is built for every ISA this machine runs.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "scene_queries.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A unit square in z = 0 made of two triangles, scaled and moved.
Soup square(float scale = 1.0f, Vec3 offset = {}) {
    Soup s;
    const auto p = [&](float x, float y) { return Point3{x * scale, y * scale, 0.0f} + offset; };
    s.add(p(0, 0), p(1, 0), p(1, 1));
    s.add(p(0, 0), p(1, 1), p(0, 1));
    return s;
}

// Rays down the z axis onto a grid of points of the square (scaled and moved the same way).
std::vector<Ray> rays_onto_square(float scale = 1.0f, Vec3 offset = {}) {
    std::vector<Ray> rays;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) {
            const Point3 target =
                Point3{(0.05f + 0.15f * i) * scale, (0.05f + 0.15f * j) * scale, 0.0f} + offset;
            rays.push_back(Ray::half_line(target + Vec3{0, 0, scale}, {0, 0, -scale}));
        }
    return rays;
}

// Every ray of `rays` must miss `scene` in every query form.
void expect_all_miss(const Scene& scene, const std::vector<Ray>& rays, const std::string& label) {
    const std::vector<QueryResult> results = query_every_form(scene, rays, label);
    for (std::size_t r = 0; r < results.size(); ++r)
        EXPECT_FALSE(results[r].hit) << label << " ray " << r << " hit";
}

// Every ray of `rays` must hit `scene` in every query form, at t within `tolerance` of `t`.
void expect_all_hit(const Scene& scene, const std::vector<Ray>& rays, float t, float tolerance,
                    const std::string& label) {
    const std::vector<QueryResult> results = query_every_form(scene, rays, label);
    for (std::size_t r = 0; r < results.size(); ++r) {
        ASSERT_TRUE(results[r].hit) << label << " ray " << r << " missed";
        EXPECT_NEAR(results[r].closest.t, t, tolerance) << label << " ray " << r;
    }
}

ErrorCode error_of(const MeshView& mesh, SceneOptions options = {}) {
    try {
        Scene scene(mesh, options);
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("kdpack: "), std::string::npos);
        return e.code();
    }
    ADD_FAILURE() << "no kdpack::Error";
    return ErrorCode::io;
}

// --- meshes -------------------------------------------------------------------------------

TEST(BadMesh, NonFiniteVerticesAreSkippedAndCountedOrAnErrorInStrictMode) {
    for (float bad : {kNaN, kInf, -kInf}) {
        Soup s = square();
        s.add({2, 0, 0}, {3, 0, 0}, {2, bad, 0}); // a third triangle with a bad vertex
        for (Isa isa : every_isa()) {
            const Scene scene = scene_for(s.view(), isa);
            EXPECT_EQ(scene.report().triangles.non_finite, 1u);
            EXPECT_EQ(scene.report().triangles.kept, 2u);
            expect_all_hit(scene, rays_onto_square(), 1.0f, 1e-6f, "non-finite vertex");
            // Rays towards the bad triangle's finite corner region miss it (no NaN hit).
            expect_all_miss(scene, {Ray::half_line({2.1f, 0.1f, 1}, {0, 0, -1})},
                            "towards the bad triangle");
        }
        SceneOptions strict;
        strict.strict = true;
        EXPECT_EQ(error_of(s.view(), strict), ErrorCode::invalid_mesh);
    }
}

TEST(BadMesh, OutOfRangeAndNegativeIndicesAreAnError) {
    Soup s = square();
    s.indices[4] = static_cast<std::uint32_t>(s.positions.size() / 3); // one past the end
    EXPECT_EQ(error_of(s.view()), ErrorCode::invalid_mesh);
    s.indices[4] = static_cast<std::uint32_t>(-1); // a negative int32 index, reinterpreted
    EXPECT_EQ(error_of(s.view()), ErrorCode::invalid_mesh);
    s.indices[4] = 0x80000000u;
    EXPECT_EQ(error_of(s.view()), ErrorCode::invalid_mesh);
}

TEST(BadMesh, BufferLengthsNotAMultipleOfThreeAreAnError) {
    Soup s = square();
    s.indices.pop_back();
    EXPECT_EQ(error_of(s.view()), ErrorCode::invalid_mesh);
    s = square();
    s.positions.pop_back();
    EXPECT_EQ(error_of({s.positions, {}}), ErrorCode::invalid_mesh);
}

TEST(BadMesh, ZeroTrianglesMakeAnEmptySceneWhereEveryRayMisses) {
    const std::vector<float> positions{0, 0, 0, 1, 0, 0, 0, 1, 0}; // vertices, no triangles
    for (const MeshView mesh : {MeshView{}, MeshView{positions, {}}})
        for (Isa isa : every_isa()) {
            const Scene scene = scene_for(mesh, isa);
            EXPECT_EQ(scene.report().triangles.kept, 0u);
            EXPECT_TRUE(scene.bounds().empty());
            expect_all_miss(scene, rays_onto_square(), "empty mesh");
            expect_all_miss(scene, {Ray::line({}, {1, 2, 3})}, "empty mesh, line");
        }
    expect_all_miss(Scene(), rays_onto_square(), "default-constructed scene");
}

TEST(BadMesh, AllTrianglesDegenerateMakeAnEmptyScene) {
    Soup s;
    s.add({0, 0, 0}, {0, 0, 0}, {0, 0, 0});          // a point
    s.add({0, 0, 0}, {1, 1, 0}, {2, 2, 0});          // collinear
    s.add({0.5f, 0, 0}, {0.5f, 1, 0}, {0.5f, 1, 0}); // two coincident corners
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(s.view(), isa);
        EXPECT_EQ(scene.report().triangles.zero_area, 3u);
        EXPECT_EQ(scene.report().triangles.kept, 0u);
        std::vector<Ray> rays = rays_onto_square();
        rays.push_back(Ray::half_line({0.5f, 0.5f, 1}, {0, 0, -1})); // through the segment
        rays.push_back(Ray::half_line({-1, -1, 0}, {1, 1, 0}));      // along the segment
        expect_all_miss(scene, rays, "degenerate");
    }
}

TEST(BadMesh, DuplicateAndCoincidentTrianglesHitOnceAtTheRightDistance) {
    Soup s;
    for (int copy = 0; copy < 5; ++copy) {
        s.add({0, 0, 0}, {1, 0, 0}, {1, 1, 0});
        s.add({0, 0, 0}, {1, 1, 0}, {0, 1, 0});
        s.add({1, 1, 0}, {0, 0, 0}, {0, 1, 0}); // coincident, other vertex order
    }
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(s.view(), isa);
        EXPECT_EQ(scene.report().triangles.kept, 15u);
        expect_all_hit(scene, rays_onto_square(), 1.0f, 1e-6f, "duplicates");
    }
}

TEST(BadMesh, AMillionTrianglesAtOnePointBuildAndMiss) {
    // 10^6 zero-area triangles at one point (rejected at precompute), plus a fan of 4096 tiny
    // real triangles sharing that point: a high-valence vertex, whose build the reference
    // budget keeps linear (docs/robustness.md, "High-valence vertices").
    Soup s;
    const Point3 p{0.25f, 0.25f, 0.0f};
    s.positions = {p.x, p.y, p.z};
    s.indices.assign(3'000'000, 0u);
    constexpr int kFan = 4096;
    for (int i = 0; i < kFan; ++i) {
        const float angle = 6.2831853f * static_cast<float>(i) / kFan;
        const float next = 6.2831853f * static_cast<float>(i + 1) / kFan;
        const Vec3 r{1e-3f * std::cos(angle), 1e-3f * std::sin(angle), 0.0f};
        const Vec3 r2{1e-3f * std::cos(next), 1e-3f * std::sin(next), 0.0f};
        s.add(p, p + r, p + r2);
    }
    const Scene scene(s.view());
    EXPECT_EQ(scene.report().triangles.zero_area, 1'000'000u);
    EXPECT_EQ(scene.report().triangles.kept, static_cast<std::size_t>(kFan));
    EXPECT_LE(scene.report().references_per_triangle, KdBuildOptions{}.max_references_per_triangle);
    std::vector<Ray> rays = {Ray::half_line({0.5f, 0.5f, 1}, {0, 0, -1}),
                             Ray::half_line({0, 0, 1}, {0, 0, -1})};
    expect_all_miss(scene, rays, "million at a point, away");
    const std::vector<QueryResult> near = query_every_form(
        scene, std::vector<Ray>{Ray::half_line(p + Vec3{5e-4f, 4e-6f, 1}, {0, 0, -1})},
        "million at a point, into the fan");
    EXPECT_TRUE(near[0].hit);
}

TEST(BadMesh, AMillionCopiesOfOneTriangleBuildOneLeafAndHitAtTheRightDistance) {
    // 10^6 coincident real triangles: no split can separate them, so the SAH makes one leaf;
    // every ray must still get exactly the plane's distance (any copy may be the hit).
    Soup s;
    s.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int copy = 0; copy < 1'000'000; ++copy)
        s.indices.insert(s.indices.end(), {0u, 1u, 2u});
    const Scene scene(s.view());
    EXPECT_EQ(scene.report().triangles.kept, 1'000'000u);
    EXPECT_EQ(scene.report().leaves, 1u);
    expect_all_hit(scene,
                   {Ray::half_line({0.25f, 0.25f, 2}, {0, 0, -1}),
                    Ray::half_line({0.1f, 0.7f, -2}, {0, 0, 1})},
                   2.0f, 1e-6f, "million copies");
    expect_all_miss(scene,
                    {Ray::half_line({0.75f, 0.75f, 1}, {0, 0, -1}),
                     Ray::half_line({0.25f, 0.25f, 1}, {1, 0, 0})},
                    "million copies, beside and parallel");
}

TEST(BadMesh, DenormalCoordinatesNeverGiveANaNHit) {
    // Triangles of denormal size have edge terms that overflow float: rejected as zero area.
    // Denormal offsets on a unit triangle are harmless.
    const Soup tiny = square(1e-40f);
    const Soup offset = square(1.0f, {1e-42f, -1e-41f, 3e-45f});
    for (Isa isa : every_isa()) {
        const Scene tiny_scene = scene_for(tiny.view(), isa);
        EXPECT_EQ(tiny_scene.report().triangles.zero_area, 2u);
        query_every_form(tiny_scene, rays_onto_square(1e-40f), "denormal triangle");
        const Scene offset_scene = scene_for(offset.view(), isa);
        expect_all_hit(offset_scene, rays_onto_square(), 1.0f, 1e-6f, "denormal offsets");
    }
}

TEST(BadMesh, CoordinatesNear1e30HitWithFiniteResults) {
    for (float scale : {1e30f, -1e30f}) {
        const Soup s = square(scale);
        for (Isa isa : every_isa()) {
            const Scene scene = scene_for(s.view(), isa);
            EXPECT_EQ(scene.report().triangles.kept, 2u);
            expect_all_hit(scene, rays_onto_square(scale), 1.0f, 1e-6f, "1e30");
        }
    }
    // A triangle 1e30 away from unit-length rays: hit at t ~ 1e30, still finite.
    const Soup far = square(1.0f, {0, 0, 1e30f});
    const Scene scene(far.view());
    expect_all_hit(scene, {Ray::half_line({0.5f, 0.25f, 0}, {0, 0, 1})}, 1e30f, 1e24f, "far");
}

// Finite coordinates so close to FLT_MAX that the precomputed plane offset overflows float:
// counted on their own (not as non-finite), an error that says why in strict mode; the rest
// of the scene is traced.
TEST(BadMesh, CoordinatesNearFltMaxAreCountedOrAnErrorInStrictMode) {
    Soup s = square();
    s.add({3e38f, 3e38f, 3e38f}, {3.3e38f, 2.7e38f, 3e38f}, {3e38f, 3.3e38f, 2.7e38f});
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(s.view(), isa);
        EXPECT_EQ(scene.report().triangles.out_of_range, 1u);
        EXPECT_EQ(scene.report().triangles.non_finite, 0u);
        EXPECT_EQ(scene.report().triangles.kept, 2u);
        expect_all_hit(scene, rays_onto_square(1.0f), 1.0f, 1e-6f, "beside FLT_MAX");
    }
    SceneOptions strict;
    strict.strict = true;
    try {
        const Scene scene(s.view(), strict);
        ADD_FAILURE() << "strict mode accepted a triangle whose terms overflow float";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_mesh);
        EXPECT_NE(std::string(e.what()).find("triangle 2"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("FLT_MAX"), std::string::npos) << e.what();
    }
}

// A scene box wider than about 1e19 overflowed the float surface area: the SAH cost was NaN
// and the tree one leaf, so every ray tested every triangle. Small triangles spread over
// +-1e36 must give a real tree with a finite cost, and be hit.
TEST(BadMesh, ScenesWiderThan1e19BuildARealTree) {
    for (float spread : {1e20f, 1e36f}) {
        Soup s;
        std::vector<Ray> rays;
        for (int i = 0; i < 64; ++i) {
            const float x = spread * (static_cast<float>(i % 8) - 3.5f) / 4.0f;
            const float y = spread * (static_cast<float>(i / 8) - 3.5f) / 4.0f;
            const float size = spread * 1e-3f;
            s.add({x, y, 0}, {x + size, y, 0}, {x, y + size, 0});
            rays.push_back(Ray::half_line({x + 0.25f * size, y + 0.25f * size, 1.0f}, {0, 0, -1}));
        }
        const Scene scene(s.view());
        const KdBuildReport& r = scene.report();
        EXPECT_GT(r.nodes, 32u) << spread;
        EXPECT_TRUE(std::isfinite(r.sah_cost)) << spread;
        EXPECT_LT(r.sah_cost, 64.0 * 20.0) << spread << ": no cheaper than one leaf of all";
        for (Isa isa : every_isa())
            expect_all_hit(scene_for(s.view(), isa), rays, 1.0f, 1e-6f, "wide scene");
    }
}

// --- rays ---------------------------------------------------------------------------------

std::vector<Ray> bad_rays() {
    const Point3 o{0.5f, 0.25f, 1.0f};
    const Vec3 d{0, 0, -1};
    std::vector<Ray> rays;
    for (float bad : {kNaN, kInf, -kInf}) {
        rays.push_back(Ray::half_line({bad, 0.25f, 1}, d));
        rays.push_back(Ray::half_line({0.5f, 0.25f, bad}, d));
        rays.push_back(Ray::half_line(o, {0, 0, bad}));
        rays.push_back(Ray::half_line(o, {bad, 0, -1}));
        if (bad != -kInf) rays.push_back(Ray{o, d, bad, kInf});    // bad tmin (-inf: a line)
        rays.push_back(Ray{o, d, 0.0f, bad == kInf ? kNaN : bad}); // bad tmax (+inf is legal)
    }
    rays.push_back(Ray::half_line(o, {0, 0, 0})); // zero direction
    rays.push_back(Ray::half_line(o, {-0.0f, 0, -0.0f}));
    rays.push_back(Ray{o, d, 2.0f, 0.5f}); // tmin > tmax
    rays.push_back(Ray{o, d, 1.5f, 1.0f}); // tmin > tmax around the hit
    rays.push_back(Ray{o, d, kInf, kInf}); // window at infinity
    rays.push_back(Ray{o, d, -kInf, -kInf});
    return rays;
}

TEST(BadRay, NaNInfAndZeroRaysAndEmptyWindowsMissOnEveryForm) {
    const Soup s = square();
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(s.view(), isa);
        expect_all_miss(scene, bad_rays(), "bad rays, " + std::string(isa_name(isa)));
        // Mixed with good rays in the same packets: the good lanes still hit.
        std::vector<Ray> mixed;
        for (const Ray& bad : bad_rays()) {
            mixed.push_back(bad);
            mixed.push_back(Ray::half_line({0.5f, 0.25f, 1.0f}, {0, 0, -1}));
        }
        const std::vector<QueryResult> results = query_every_form(scene, mixed, "mixed");
        for (std::size_t r = 0; r < results.size(); ++r)
            EXPECT_EQ(results[r].hit, r % 2 == 1) << "mixed ray " << r;
    }
}

TEST(BadRay, DenormalAndHugeDirectionsNeverGiveANaNHit) {
    const Soup s = square();
    const Point3 o{0.5f, 0.25f, 1.0f};
    std::vector<Ray> rays;
    for (float len : {1e-45f, 1e-40f, 1e-30f, 1e30f, FLT_MAX})
        rays.push_back(Ray::half_line(o, {0, 0, -len}));
    rays.push_back(Ray::half_line(o, {1e-45f, 1e-45f, -1.0f}));
    for (Isa isa : every_isa()) {
        const std::vector<QueryResult> results =
            query_every_form(scene_for(s.view(), isa), rays, "denormal/huge direction");
        // Unit-scale directions (and huge ones) must hit; denormal lengths may overflow 1/D.
        EXPECT_TRUE(results[2].hit && results[3].hit && results[5].hit);
        EXPECT_NEAR(results[3].closest.t, 1e-30f, 1e-36f);
    }
}

} // namespace
