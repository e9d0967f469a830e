// The traversal counters of the query context (kdpack/query.hpp): counts that could be wrong.
// A packet of identical rays walks the tree exactly as one of them does, so its counts are
// that ray's, per register packet, with every per-lane count times the lanes; a coherent group
// of them is one traversal. The counting path finds what the plain path finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "kd_test_support.hpp"
#include "kdpack/scene.hpp"
#include "scene_test_support.hpp"

namespace kdpack::test {
namespace {

const TestMesh& soup() {
    static const TestMesh mesh = random_soup(3000, 11);
    return mesh;
}

/// A few rays through the soup that visit many nodes: from outside, across the box.
std::vector<Ray> probe_rays() {
    std::vector<Ray> rays;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.1f, 0.9f);
    for (int i = 0; i < 24; ++i)
        rays.push_back(
            Ray::half_line({-0.5f, u(rng), u(rng)}, {1.0f, u(rng) - 0.5f, u(rng) - 0.5f}));
    return rays;
}

TraversalStats single_ray_stats(const Scene& scene, Ray ray) {
    TraversalStats s;
    Hit hit;
    scene.intersect(ray, hit, {.stats = &s});
    return s;
}

/// The counts of `register_packets` packets of `lanes_per_packet` copies of the ray that
/// counted `s`.
TraversalStats expected_packet(const TraversalStats& s, std::uint64_t register_packets,
                               std::uint64_t lanes_per_packet) {
    TraversalStats e;
    e.rays = register_packets * lanes_per_packet;
    e.packets = register_packets * s.packets;
    e.inner_steps = register_packets * s.inner_steps;
    e.leaves = register_packets * s.leaves;
    e.triangle_tests = register_packets * s.triangle_tests;
    e.lane_triangle_tests = register_packets * lanes_per_packet * s.lane_triangle_tests;
    e.active_lane_steps = register_packets * lanes_per_packet * s.active_lane_steps;
    return e;
}

std::string describe(const TraversalStats& s) {
    return "rays " + std::to_string(s.rays) + " packets " + std::to_string(s.packets) + " steps " +
           std::to_string(s.inner_steps) + " leaves " + std::to_string(s.leaves) + " tests " +
           std::to_string(s.triangle_tests) + " lane tests " +
           std::to_string(s.lane_triangle_tests) + " lane steps " +
           std::to_string(s.active_lane_steps);
}

template <int W>
void check_identical_rays(Isa isa) {
    const Scene scene = scene_with_isa(soup().view(), isa);
    // A register packet has the ISA's width; the scalar fallback traces each lane alone.
    const int register_width = isa == Isa::scalar ? 1 : isa_width(isa) < W ? isa_width(isa) : W;
    const std::uint64_t register_packets = static_cast<std::uint64_t>(W / register_width);
    int all[W];
    std::fill(all, all + W, -1);
    for (const Ray& ray : probe_rays()) {
        const TraversalStats one = single_ray_stats(scene, ray);
        ASSERT_EQ(one.packets, 1u);
        RayPacket<W> packet;
        HitPacket<W> hits;
        clear_hits(hits);
        for (int i = 0; i < W; ++i)
            set_ray(packet, i, ray);
        TraversalStats counted;
        scene.intersect(packet, hits, std::span<const int, W>(all, W), {.stats = &counted});
        const TraversalStats expected =
            expected_packet(one, register_packets, static_cast<std::uint64_t>(register_width));
        EXPECT_EQ(counted, expected) << isa_name(isa) << " W " << W << ": got " << describe(counted)
                                     << ", expected " << describe(expected);
        // Occlusion stops at the first hit: never more steps than the closest hit.
        TraversalStats shadow;
        RayPacket<W> again = packet;
        scene.occluded(again, std::span<const int, W>(all, W), {.stats = &shadow});
        EXPECT_LE(shadow.inner_steps, counted.inner_steps);
        EXPECT_EQ(shadow.rays, counted.rays);
    }
}

TEST(TraversalStats, APacketOfIdenticalRaysCountsOneRaysWalkPerRegisterPacket) {
    for (Isa isa : runnable_isas()) {
        check_identical_rays<4>(isa);
        check_identical_rays<8>(isa);
        check_identical_rays<16>(isa);
    }
}

// A coherent group of kGroupRays identical rays is one traversal of one ray's walk; traced
// incoherently it is one traversal per register packet (which culls nothing).
TEST(TraversalStats, ACoherentGroupIsOneTraversal) {
    for (Isa isa : runnable_isas()) {
        if (isa == Isa::scalar) continue; // the scalar fallback has no group traversal
        const Scene scene = scene_with_isa(soup().view(), isa);
        const auto register_packets = static_cast<std::uint64_t>(kGroupRays / isa_width(isa));
        for (const Ray& ray : probe_rays()) {
            const TraversalStats one = single_ray_stats(scene, ray);
            std::vector<RayPacket<16>> packets(kGroupRays / 16);
            std::vector<HitPacket<16>> hits(packets.size());
            for (std::size_t m = 0; m < packets.size(); ++m) {
                clear_hits(hits[m]);
                for (int i = 0; i < 16; ++i)
                    set_ray(packets[m], i, ray);
            }
            const std::vector<int> valid(kGroupRays, -1);
            TraversalStats group, incoherent;
            std::vector<RayPacket<16>> copy = packets;
            std::vector<HitPacket<16>> copy_hits = hits;
            scene.intersect<16>(packets, hits, valid, {.stats = &group});
            scene.intersect<16>(copy, copy_hits, valid,
                                {.stats = &incoherent, .coherence = Coherence::incoherent});
            EXPECT_EQ(group.packets, 1u) << isa_name(isa);
            EXPECT_EQ(group.inner_steps, one.inner_steps) << isa_name(isa);
            EXPECT_EQ(group.leaves, one.leaves) << isa_name(isa);
            EXPECT_EQ(group.rays, std::uint64_t{kGroupRays});
            EXPECT_EQ(group.active_lane_steps, kGroupRays * one.active_lane_steps);
            // Identical rays share one origin: each triangle the ray tests is either culled by
            // the group's (thin) frustum once or tested by every register packet.
            EXPECT_LE(group.culled_triangles, one.triangle_tests) << isa_name(isa);
            EXPECT_EQ(group.triangle_tests,
                      register_packets * (one.triangle_tests - group.culled_triangles))
                << isa_name(isa);
            EXPECT_EQ(incoherent.culled_triangles, 0u) << isa_name(isa);
            EXPECT_EQ(incoherent.packets, register_packets) << isa_name(isa);
            EXPECT_EQ(incoherent.inner_steps, register_packets * one.inner_steps);
            for (std::size_t m = 0; m < packets.size(); ++m)
                for (int i = 0; i < 16; ++i) {
                    EXPECT_EQ(packets[m].tfar[i], copy[m].tfar[i]);
                    EXPECT_EQ(hits[m].prim_id[i], copy_hits[m].prim_id[i]);
                }
        }
    }
}

// Counting changes nothing: the counted and the plain forms give the same bits.
TEST(TraversalStats, CountingDoesNotChangeTheAnswers) {
    const std::vector<Ray> rays = camera_rays({0.5f, 0.5f, -1.0f}, {0.5f, 0.5f, 0.5f}, 4, 4, 8);
    for (Isa isa : runnable_isas()) {
        const Scene scene = scene_with_isa(soup().view(), isa);
        std::vector<Hit> plain(rays.size()), counted(rays.size());
        TraversalStats stats;
        scene.intersect(rays, plain);
        scene.intersect(rays, counted, {.stats = &stats});
        for (std::size_t i = 0; i < rays.size(); ++i) {
            EXPECT_EQ(plain[i].prim, counted[i].prim);
            EXPECT_EQ(plain[i].t, counted[i].t);
        }
        EXPECT_EQ(stats.rays, rays.size());
        EXPECT_GT(stats.inner_steps, 0u);
        // No visit counts more active lanes than a group holds.
        EXPECT_LE(stats.active_lane_steps,
                  std::uint64_t{kGroupRays} * (stats.inner_steps + stats.leaves));
    }
}

} // namespace
} // namespace kdpack::test
