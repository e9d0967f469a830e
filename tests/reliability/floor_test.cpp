// A detailed model on a huge ground plane (docs/robustness.md, "A model on a huge floor"): the
// split band is local to where a ray meets a split plane, so the floor's size must not widen
// the model's cells. Checked by the traversal's counters against the same model on a small
// floor (a timing threshold would be noise), and by the answers of every query form, in the
// default and in the watertight mode.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "scene_queries.hpp"
#include "scene_test_support.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

/// A sphere of radius 0.1 (5,120 triangles) resting on a square floor of half-size `half` at
/// y = -0.1, the floor's two triangles last (prims 5120 and 5121).
TestMesh model_on_floor(float half) {
    TestMesh mesh = icosphere(4);
    for (float& x : mesh.positions)
        x *= 0.1f;
    const float y = -0.1f;
    const std::uint32_t a = mesh.add_vertex({-half, y, -half}),
                        b = mesh.add_vertex({half, y, -half}), c = mesh.add_vertex({half, y, half}),
                        d = mesh.add_vertex({-half, y, half});
    mesh.indices.insert(mesh.indices.end(), {a, c, b, a, d, c});
    return mesh;
}

constexpr std::uint32_t kModelTriangles = 5120;

/// 32 x 32 camera rays from above and in front of the model, looking at it: most hit the
/// model, the rest the floor around it.
std::vector<Ray> view_rays() {
    return camera_rays({0.0f, 0.08f, 0.2f}, {0.0f, -0.02f, 0.0f}, 4, 4, 8);
}

struct Work {
    TraversalStats single, packets, stream;
};

/// The counted work of the single-ray, 16-wide packet and stream queries on `rays`, and the
/// single-ray hits.
Work work_of(const Scene& scene, const std::vector<Ray>& rays, std::vector<Hit>& hits) {
    Work w;
    hits.assign(rays.size(), Hit{});
    for (std::size_t i = 0; i < rays.size(); ++i) {
        Ray ray = rays[i];
        scene.intersect(ray, hits[i], {.stats = &w.single});
    }
    const int valid[16] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    for (std::size_t base = 0; base + 16 <= rays.size(); base += 16) {
        RayPacket<16> packet;
        HitPacket<16> packet_hits;
        clear_hits(packet_hits);
        for (int i = 0; i < 16; ++i)
            set_ray(packet, i, rays[base + i]);
        scene.intersect(packet, packet_hits, valid, {.stats = &w.packets});
    }
    std::vector<Hit> stream(rays.size());
    scene.intersect(rays, stream, {.stats = &w.stream});
    return w;
}

/// How many floats lie between a and b (finite, of one sign).
std::int64_t ulps_apart(float a, float b) {
    return std::llabs(std::int64_t{std::bit_cast<std::int32_t>(a)} -
                      std::int64_t{std::bit_cast<std::int32_t>(b)});
}

double steps_per_ray(const TraversalStats& s) {
    return static_cast<double>(s.inner_steps + s.leaves) / static_cast<double>(s.rays);
}

} // namespace

// With the band of the whole scene's largest coordinate a huge floor made every ray visit
// most of the model's cells (docs/kdtree.md, "Robustness"); the tree itself is about the same
// whatever the floor's size.
TEST(Floor, AHugeFloorDoesNotWidenTheModelsCells) {
    const std::vector<Ray> rays = view_rays();
    const TestMesh small = model_on_floor(1.0f);
    std::vector<Hit> small_hits;
    const Work reference = work_of(Scene(small.view()), rays, small_hits);
    std::size_t on_model = 0;
    for (const Hit& h : small_hits)
        on_model += h.valid() && h.prim < kModelTriangles ? 1 : 0;
    ASSERT_GT(on_model, rays.size() / 3) << "the view must look at the model";

    for (float half : {1e3f, 1e5f, 1e7f, 1e12f}) {
        const TestMesh big = model_on_floor(half);
        const Scene scene(big.view());
        std::vector<Hit> hits;
        const Work w = work_of(scene, rays, hits);
        const std::string where = "floor half-size " + std::to_string(half);
        // Every form within 2x the small floor's steps (the trees differ a little: the floor's
        // clipped pieces give different candidate planes); the old band took 1000x at 1e5.
        EXPECT_LT(steps_per_ray(w.single), 2.0 * steps_per_ray(reference.single)) << where;
        EXPECT_LT(steps_per_ray(w.packets), 2.0 * steps_per_ray(reference.packets)) << where;
        EXPECT_LT(steps_per_ray(w.stream), 2.0 * steps_per_ray(reference.stream)) << where;
        EXPECT_LT(static_cast<double>(w.single.triangle_tests),
                  2.0 * static_cast<double>(reference.single.triangle_tests))
            << where;
        // The same model hits: the same triangle at the same t as on the small floor.
        for (std::size_t i = 0; i < rays.size(); ++i) {
            if (!small_hits[i].valid() || small_hits[i].prim >= kModelTriangles) continue;
            ASSERT_TRUE(hits[i].valid()) << where << ", ray " << i;
            EXPECT_EQ(hits[i].prim, small_hits[i].prim) << where << ", ray " << i;
            EXPECT_EQ(hits[i].t, small_hits[i].t) << where << ", ray " << i;
        }
    }
}

// Every query form on every ISA agrees with the single-ray answer on the huge floor, and
// brute force over the same triangles finds the same closest hits.
TEST(Floor, EveryFormAgreesWithBruteForceOnAHugeFloor) {
    const TestMesh big = model_on_floor(1e6f);
    const BruteForce reference(big.view());
    std::vector<Ray> rays = view_rays();
    // Rays grazing the floor towards the horizon and rays along the floor's axes.
    for (int i = 0; i < 64; ++i) {
        const float x = -0.2f + 0.4f * static_cast<float>(i) / 64.0f;
        rays.push_back(Ray::half_line({x, -0.05f, 2.0f}, {0.01f * x, -0.001f, -1.0f}));
        rays.push_back(Ray::half_line({x, 0.3f, 0.0f}, {0.0f, -1.0f, 0.0f}));
    }
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(big.view(), isa);
        const std::vector<QueryResult> results =
            query_every_form(scene, rays, "floor 1e6, " + std::string(isa_name(isa)));
        std::size_t hits = 0;
        for (std::size_t r = 0; r < rays.size(); ++r) {
            const Hit expected = reference.closest(rays[r]);
            ASSERT_EQ(results[r].hit, expected.valid()) << isa_name(isa) << " ray " << r;
            if (!expected.valid()) continue;
            ++hits;
            EXPECT_EQ(results[r].closest.t, expected.t) << isa_name(isa) << " ray " << r;
        }
        EXPECT_GT(hits, rays.size() / 2);
    }
}

// The watertight mode decides a hit by the edge functions but takes t from the triangle's
// plane, as the default mode does; with t interpolated from the vertices (Woop et al.) the
// floor's t was off by up to 6.6 % at half-size 1e5 and the mode took the floor for the model
// or the model for the floor (docs/robustness.md, "Watertight mode"). Every query form on
// every ISA: the default mode's surface, and its t within 4 ulps.
TEST(Floor, TheWatertightModeFindsTheDefaultModesHitsOnAHugeFloor) {
    const std::vector<Ray> rays = view_rays();
    SceneOptions tight;
    tight.watertight = true;
    for (float half : {1e3f, 1e5f, 1e7f}) {
        const TestMesh big = model_on_floor(half);
        const Scene reference(big.view());
        for (Isa isa : every_isa()) {
            const std::string where =
                "floor half-size " + std::to_string(half) + ", " + std::string(isa_name(isa));
            const std::vector<QueryResult> results =
                query_every_form(scene_for(big.view(), isa, tight), rays, where + " watertight");
            std::size_t on_model = 0;
            for (std::size_t r = 0; r < rays.size(); ++r) {
                Ray ray = rays[r];
                Hit expected;
                if (!reference.intersect(ray, expected)) continue;
                const Hit& got = results[r].closest;
                ASSERT_TRUE(results[r].hit) << where << ", ray " << r;
                const bool model = expected.prim < kModelTriangles;
                on_model += model ? 1 : 0;
                // The floor's two triangles share a diagonal: either may take a ray through it.
                if (model)
                    EXPECT_EQ(got.prim, expected.prim) << where << ", ray " << r;
                else
                    EXPECT_GE(got.prim, kModelTriangles) << where << ", ray " << r;
                EXPECT_LE(ulps_apart(got.t, expected.t), 4)
                    << where << ", ray " << r << ": t " << got.t << " vs " << expected.t;
            }
            EXPECT_GT(on_model, rays.size() / 3) << where;
        }
    }
}
