// The Embree adapter: every query mode finds a known triangle with the right t, u, v; misses
// and inactive lanes are left untouched; sanitized NaN rays are safe; build reports memory.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "kdpack/error.hpp"
#include "kdpack_tools/embree_ray.hpp"
#include "kdpack_tools/embree_scene.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::tools {
namespace {

/// The unit square at z = 5 as two triangles: prim 0 below the diagonal x + y = 1, prim 1 above.
Mesh square() {
    Mesh m;
    m.name = "square";
    m.positions = {0, 0, 5, 1, 0, 5, 0, 1, 5, 1, 1, 5};
    m.indices = {0, 1, 2, 1, 3, 2};
    return m;
}

struct Probe {
    Ray ray;
    std::uint32_t prim; // kInvalidPrim: a miss
    float u, v;
};

// Down the z axis at points with known barycentrics; the last one misses.
const std::array<Probe, 3> kProbes = {{
    {Ray::half_line({0.25f, 0.25f, 0}, {0, 0, 1}), 0, 0.25f, 0.25f},
    {Ray::half_line({0.75f, 0.5f, 0}, {0, 0, 1}), 1, 0.25f, 0.25f},
    {Ray::half_line({2.0f, 2.0f, 0}, {0, 0, 1}), kInvalidPrim, 0, 0},
}};

struct Mode {
    EmbreeQuality quality;
    EmbreeFlags flags;
    Coherence coherence;
};

std::vector<Mode> all_modes() {
    std::vector<Mode> modes;
    for (auto q : {EmbreeQuality::low, EmbreeQuality::medium, EmbreeQuality::high})
        for (auto f : {EmbreeFlags::fast, EmbreeFlags::robust})
            for (auto c : {Coherence::coherent, Coherence::incoherent})
                modes.push_back({q, f, c});
    return modes;
}

std::string describe(const Mode& m) {
    return std::string(name(m.quality)) + "/" + name(m.flags) + "/" +
           (m.coherence == Coherence::coherent ? "coherent" : "incoherent");
}

void expect_probe_hit(const Hit& hit, const Probe& p, const std::string& context) {
    EXPECT_EQ(hit.prim, p.prim) << context;
    if (p.prim == kInvalidPrim) return;
    EXPECT_NEAR(hit.t, 5.0f, 1e-5f) << context;
    EXPECT_NEAR(hit.u, p.u, 1e-5f) << context;
    EXPECT_NEAR(hit.v, p.v, 1e-5f) << context;
    // Both triangles of the square wind counter-clockwise seen from +z: Embree's
    // Ng = (v1 - v0) x (v2 - v0) = (0, 0, 1), twice their area.
    EXPECT_EQ(hit.geom, 0u) << context;
    EXPECT_EQ(hit.Ng, (Vec3{0, 0, 1})) << context;
}

class EmbreeAdapter : public ::testing::Test {
  protected:
    EmbreeDevice device_;
    Mesh mesh_ = square();
};

TEST_F(EmbreeAdapter, SingleRaysHitTheKnownTriangleInEveryMode) {
    for (const Mode& mode : all_modes()) {
        const EmbreeScene scene(device_, mesh_.view(), mode.quality, mode.flags);
        for (const Probe& p : kProbes) {
            Ray ray = p.ray;
            Hit hit;
            const bool found = scene.intersect1(ray, hit, mode.coherence);
            EXPECT_EQ(found, p.prim != kInvalidPrim) << describe(mode);
            expect_probe_hit(hit, p, describe(mode) + " intersect1");
            EXPECT_EQ(ray.tmax, found ? hit.t : kInfinity) << describe(mode);
            EXPECT_EQ(scene.occluded1(p.ray, mode.coherence), found) << describe(mode);
            Ray short_ray = p.ray;
            short_ray.tmax = 4.0f; // ends before the square
            EXPECT_FALSE(scene.occluded1(short_ray, mode.coherence)) << describe(mode);
        }
    }
}

template <int W>
void check_packets(const EmbreeScene& scene, Coherence coherence, const std::string& context) {
    RayPacket<W> rays{};
    HitPacket<W> hits{};
    clear_hits(hits);
    std::array<int, W> valid{};
    for (int i = 0; i < W; ++i) {
        set_ray(rays, i, kProbes[i % kProbes.size()].ray);
        valid[i] = i % 4 == 3 ? 0 : -1; // every fourth lane inactive
    }
    scene.intersect<W>(rays, hits, valid, coherence);
    for (int i = 0; i < W; ++i) {
        const Probe& p = kProbes[i % kProbes.size()];
        const std::string lane = context + " lane " + std::to_string(i);
        if (valid[i] == 0) {
            EXPECT_EQ(hits.prim_id[i], kInvalidPrim) << lane << " inactive lane written";
            EXPECT_EQ(rays.tfar[i], kInfinity) << lane;
            continue;
        }
        expect_probe_hit(hit_at(rays, hits, i), p, lane);
        if (p.prim != kInvalidPrim) {
            EXPECT_EQ(hits.geom_id[i], 0u) << lane;
            EXPECT_EQ(hits.inst_id[i], kInvalidPrim) << lane;
        } else {
            EXPECT_EQ(rays.tfar[i], kInfinity) << lane << " miss written";
        }
    }

    RayPacket<W> shadow{};
    for (int i = 0; i < W; ++i)
        set_ray(shadow, i, kProbes[i % kProbes.size()].ray);
    scene.occluded<W>(shadow, valid, coherence);
    for (int i = 0; i < W; ++i) {
        const bool expect = valid[i] != 0 && kProbes[i % kProbes.size()].prim != kInvalidPrim;
        EXPECT_EQ(shadow.tfar[i], expect ? -kInfinity : kInfinity) << context << " lane " << i;
    }
}

TEST_F(EmbreeAdapter, PacketsHitTheKnownTriangleInEveryModeAndWidth) {
    for (const Mode& mode : all_modes()) {
        const EmbreeScene scene(device_, mesh_.view(), mode.quality, mode.flags);
        check_packets<4>(scene, mode.coherence, describe(mode) + " W=4");
        check_packets<8>(scene, mode.coherence, describe(mode) + " W=8");
        check_packets<16>(scene, mode.coherence, describe(mode) + " W=16");
    }
}

TEST_F(EmbreeAdapter, StreamsHitTheKnownTriangleInEveryMode) {
    std::vector<Ray> rays;
    for (int i = 0; i < 200; ++i) // several streams of kStreamSize and a partial one
        rays.push_back(kProbes[i % kProbes.size()].ray);
    for (const Mode& mode : all_modes()) {
        const EmbreeScene scene(device_, mesh_.view(), mode.quality, mode.flags);
        std::vector<Hit> hits(rays.size());
        std::vector<std::uint8_t> occluded(rays.size(), 7);
        scene.intersect1M(rays, hits, mode.coherence);
        scene.occluded1M(rays, occluded, mode.coherence);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const Probe& p = kProbes[i % kProbes.size()];
            expect_probe_hit(hits[i], p, describe(mode) + " ray " + std::to_string(i));
            EXPECT_EQ(occluded[i], p.prim != kInvalidPrim ? 1 : 0) << describe(mode) << " " << i;
        }
    }
    const EmbreeScene scene(device_, mesh_.view());
    std::vector<Hit> too_few(3);
    EXPECT_THROW(scene.intersect1M(rays, too_few, Coherence::incoherent), Error);
}

TEST_F(EmbreeAdapter, SanitizedNanAndInfRaysAreSafeMisses) {
    const EmbreeScene scene(device_, mesh_.view());
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    for (Ray r : {Ray{{kNaN, 0.25f, 0}, {0, 0, 1}}, Ray{{0.25f, 0.25f, 0}, {0, kNaN, 1}},
                  Ray{{0.25f, 0.25f, -kInfinity}, {0, 0, 1}},
                  Ray{{0.25f, 0.25f, 0}, {0, 0, 1}, kNaN}, Ray{{0.25f, 0.25f, 0}, {0, 0, 1e30f}}}) {
        ASSERT_TRUE(sanitize_for_embree(r));
        Hit hit;
        EXPECT_FALSE(scene.intersect1(r, hit, Coherence::incoherent));
        EXPECT_FALSE(scene.occluded1(r, Coherence::incoherent));
    }
    // A line through the square keeps its forward hit once tmin is clamped.
    Ray line = Ray::line({0.25f, 0.25f, 0}, {0, 0, 1});
    ASSERT_TRUE(sanitize_for_embree(line));
    Hit hit;
    EXPECT_TRUE(scene.intersect1(line, hit, Coherence::incoherent));
    EXPECT_NEAR(hit.t, 5.0f, 1e-5f);
}

TEST_F(EmbreeAdapter, RandomRaysOnAGridAgreeWithTheAnalyticPlane) {
    const Mesh grid = make_grid(32); // y = 0, x and z in [0, 32]
    const EmbreeScene scene(device_, grid.view(), EmbreeQuality::high, EmbreeFlags::robust);
    Rng rng(5);
    int hits_seen = 0;
    for (int i = 0; i < 10000; ++i) {
        Ray r = Ray::half_line({rng.uniform(-4, 36), rng.uniform(0.5f, 10), rng.uniform(-4, 36)},
                               {rng.uniform(-1, 1), rng.uniform(-1, -0.05f), rng.uniform(-1, 1)});
        const float t = -r.origin.y / r.direction.y;
        const Point3 p = r.at(t);
        const bool inside = p.x > 1e-3f && p.x < 32 - 1e-3f && p.z > 1e-3f && p.z < 32 - 1e-3f;
        const bool outside = p.x < -1e-3f || p.x > 32 + 1e-3f || p.z < -1e-3f || p.z > 32 + 1e-3f;
        Hit hit;
        const bool found = scene.intersect1(r, hit, Coherence::incoherent);
        if (inside) {
            ASSERT_TRUE(found) << i;
            EXPECT_NEAR(hit.t, t, 1e-4f * t) << i;
            ++hits_seen;
        }
        if (outside) {
            EXPECT_FALSE(found) << i;
        }
    }
    EXPECT_GT(hits_seen, 3000);
}

TEST_F(EmbreeAdapter, BuildReportsTimeAndMemory) {
    const Mesh sphere = make_icosphere(5); // 20,480 triangles
    const std::int64_t before = device_.bytes();
    {
        const EmbreeScene scene(device_, sphere.view(), EmbreeQuality::high);
        EXPECT_GT(scene.build_ms(), 0.0);
        EXPECT_GT(scene.bytes(), 20480 * 16); // at least a few bytes per triangle
        EXPECT_GE(scene.peak_build_bytes(), scene.bytes());
        EXPECT_EQ(device_.bytes() - before, scene.bytes());
    }
    EXPECT_LT(device_.bytes(), before + 1024 * 1024); // released (Embree may keep a little)
}

// Several geometries: geomID in list order and prim_id within the geometry, as kdpack::Scene
// numbers them, and geometry masks that rays (single, packet, stream) carry to Embree.
TEST_F(EmbreeAdapter, SeveralGeometriesReportTheirIdAndHonourMasks) {
    Mesh near_square = square(); // z = 5
    Mesh far_square = square();
    for (std::size_t i = 2; i < far_square.positions.size(); i += 3)
        far_square.positions[i] = 7.0f;
    const SceneGeometry geometries[] = {{far_square.view(), 0x1u}, {near_square.view(), 0x2u}};
    const EmbreeScene scene(device_, geometries, EmbreeQuality::high, EmbreeFlags::robust);
    Ray ray = kProbes[1].ray; // prim 1 of either square
    Hit hit;
    ASSERT_TRUE(scene.intersect1(ray, hit));
    EXPECT_EQ(hit.geom, 1u);
    EXPECT_EQ(hit.prim, 1u);
    EXPECT_NEAR(hit.t, 5.0f, 1e-5f);

    Ray masked = kProbes[1].ray;
    masked.mask = 0x1u; // skips the near square
    ASSERT_TRUE(scene.intersect1(masked, hit));
    EXPECT_EQ(hit.geom, 0u);
    EXPECT_NEAR(hit.t, 7.0f, 1e-5f);
    masked.mask = 0x4u; // skips both
    masked.tmax = kInfinity;
    EXPECT_FALSE(scene.occluded1(masked));

    const std::vector<Ray> rays = {kProbes[0].ray, masked};
    std::vector<Hit> hits(rays.size());
    scene.intersect1M(rays, hits, Coherence::incoherent);
    EXPECT_EQ(hits[0].geom, 1u);
    EXPECT_EQ(hits[0].prim, 0u);
    EXPECT_FALSE(hits[1].valid());

    RayPacket<4> packet{};
    HitPacket<4> packet_hits{};
    clear_hits(packet_hits);
    for (int lane = 0; lane < 4; ++lane) {
        Ray r = kProbes[0].ray;
        r.mask = lane % 2 == 0 ? 0xffffffffu : 0x1u;
        set_ray(packet, lane, r);
    }
    const std::array<int, 4> valid = {-1, -1, -1, -1};
    scene.intersect<4>(packet, packet_hits, valid, Coherence::incoherent);
    EXPECT_EQ(packet_hits.geom_id[0], 1u);
    EXPECT_EQ(packet_hits.geom_id[1], 0u);
    EXPECT_NEAR(packet.tfar[1], 7.0f, 1e-5f);
}

TEST_F(EmbreeAdapter, BadInputIsAKdpackError) {
    EXPECT_THROW(EmbreeDevice("threads=two,bogus_option=1"), Error);
    Mesh bad = square();
    bad.indices[5] = 4;
    EXPECT_THROW(EmbreeScene(device_, bad.view()), Error);
    bad.indices.pop_back();
    EXPECT_THROW(EmbreeScene(device_, bad.view()), Error);
}

} // namespace
} // namespace kdpack::tools
