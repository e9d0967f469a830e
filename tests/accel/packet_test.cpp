// Packet traversal: every lane of every 4-, 8- and 16-wide packet equals the single-ray
// traversal (same t bit for bit, same prim or a true tie, same u, v), and a sample equals
// the exhaustive reference, for every ISA this CPU runs (forced with SceneOptions::isa).
// Ray sets: coherent camera packets from outside and from inside, mixed-sign random rays
// (from outside, inside, axis-parallel, lines, windows), rays lying in split planes;
// partially active masks; inactive lanes must be left bit for bit untouched. Any-hit must
// agree with single-ray occlusion and with the closest hit.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/scene.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;
using test::camera_rays;
using test::hits_at;
using test::Masks;
using test::poison;
using test::runnable_isas;
using test::same_lane;
using test::split_plane_rays;
using test::Tally;
using test::TestMesh;

template <int W>
struct Packets {
    RayPacket<W> rays;
    HitPacket<W> hits;
};

/// Records a failure, printing only the first few.
void fail(Tally& tally, const std::string& label, std::size_t ray, const Ray& r,
          const std::string& what) {
    if (tally.failures++ < 5)
        ADD_FAILURE() << label << " ray " << ray << " o=(" << r.origin.x << "," << r.origin.y << ","
                      << r.origin.z << ") d=(" << r.direction.x << "," << r.direction.y << ","
                      << r.direction.z << ") window=[" << r.tmin << "," << r.tmax << "]: " << what;
}

/// Traces `rays` W at a time as packets (closest hit and occlusion) and checks every lane
/// against the single-ray queries, and every `brute_stride`-th ray against brute force.
template <int W>
Tally check_packets(const Scene& scene, const BruteForce& reference, std::span<const Ray> rays,
                    Masks masks, std::size_t brute_stride, const std::string& label) {
    Tally tally;
    std::mt19937 rng(1234 + W);
    for (std::size_t base = 0; base < rays.size(); base += W) {
        const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - base));
        Packets<W> before;
        poison(before.rays, before.hits, static_cast<std::uint32_t>(base));
        int valid[W] = {};
        for (int i = 0; i < n; ++i) {
            valid[i] = (masks == Masks::all || rng() % 3 != 0) ? -1 : 0;
            if (!valid[i]) continue;
            set_ray(before.rays, i, rays[base + i]);
            before.hits.prim_id[i] = kInvalidPrim;
        }
        Packets<W> closest = before, occluded = before;
        scene.intersect(closest.rays, closest.hits, valid);
        scene.occluded(occluded.rays, valid);

        for (int i = 0; i < W; ++i) {
            const std::size_t index = base + i;
            if (!valid[i]) {
                if (!same_lane(closest.rays, closest.hits, before.rays, before.hits, i) ||
                    !same_lane(occluded.rays, occluded.hits, before.rays, before.hits, i))
                    fail(tally, label, index, ray_at(before.rays, i), "inactive lane was written");
                continue;
            }
            ++tally.lanes;
            const Ray& ray = rays[index];
            Ray single_ray = ray;
            Hit single;
            const bool single_hit = scene.intersect(single_ray, single);
            const bool single_occluded = scene.occluded(ray);
            const bool packet_hit = closest.hits.prim_id[i] != kInvalidPrim;
            const bool packet_occluded = occluded.rays.tfar[i] == -kInfinity;
            tally.hits += packet_hit;
            if (packet_hit != single_hit || packet_occluded != single_occluded ||
                packet_occluded != packet_hit) {
                fail(tally, label, index, ray,
                     "packet hit/occluded " + std::to_string(packet_hit) + "/" +
                         std::to_string(packet_occluded) + ", single " +
                         std::to_string(single_hit) + "/" + std::to_string(single_occluded));
                continue;
            }
            if (!packet_occluded &&
                !same_lane(occluded.rays, occluded.hits, before.rays, before.hits, i))
                fail(tally, label, index, ray, "unoccluded lane was written");
            if (!packet_hit) {
                if (!same_lane(closest.rays, closest.hits, before.rays, before.hits, i))
                    fail(tally, label, index, ray, "lane without a hit was written");
                continue;
            }
            const float t = closest.rays.tfar[i];
            const std::uint32_t prim = closest.hits.prim_id[i];
            const bool same_prim = prim == single.prim && closest.hits.u[i] == single.u &&
                                   closest.hits.v[i] == single.v;
            if (t != single.t || !(same_prim || hits_at(reference, prim, ray, t)) ||
                closest.hits.geom_id[i] != 0 || closest.hits.inst_id[i] != kInvalidPrim) {
                fail(tally, label, index, ray,
                     "packet t=" + std::to_string(t) + " prim=" + std::to_string(prim) +
                         ", single t=" + std::to_string(single.t) +
                         " prim=" + std::to_string(single.prim));
                continue;
            }
            if (brute_stride != 0 && index % brute_stride == 0) {
                const Hit expected = reference.closest(ray);
                const float tol = 1e-5f * (std::fabs(expected.t) + 1e-3f);
                if (!expected.valid() || std::fabs(t - expected.t) > tol ||
                    !(prim == expected.prim || hits_at(reference, prim, ray, t)))
                    fail(tally, label, index, ray,
                         "packet t=" + std::to_string(t) + " prim=" + std::to_string(prim) +
                             ", brute force t=" + std::to_string(expected.t) +
                             " prim=" + std::to_string(expected.prim));
            }
        }
    }
    EXPECT_EQ(tally.failures, 0u) << label << ": " << tally.failures << " failures in "
                                  << tally.lanes << " lanes";
    return tally;
}

/// The ray sets of one scene: camera packets in tiles matching W (outside and inside the
/// box), mixed random rays, rays in split planes.
struct RaySets {
    std::vector<Ray> camera_outside, camera_inside, mixed, in_planes;
};

RaySets ray_sets(const Scene& scene, int tile_w, int tile_h, std::size_t count) {
    const Box3 box = scene.bounds();
    const Point3 center = box.center();
    const float radius = length(box.diagonal());
    const int tiles = static_cast<int>(std::sqrt(count / double(tile_w * tile_h)));
    RaySets sets;
    sets.camera_outside =
        camera_rays(center + Vec3{0.4f, 0.5f, 1.1f} * radius, center, tile_w, tile_h, tiles);
    sets.camera_inside = camera_rays(center + Vec3{0.01f, -0.02f, 0.03f} * radius,
                                     center + Vec3{1, 0.2f, 0.1f}, tile_w, tile_h, tiles);
    sets.mixed = test::random_rays(box, count, 77);
    sets.in_planes = split_plane_rays(scene, count / 4, 78, 1);
    return sets;
}

template <int W>
void check_width(const std::string& name, const Scene& scene, const BruteForce& reference,
                 std::size_t count) {
    constexpr int kTileW = W == 4 ? 2 : 4, kTileH = W / kTileW;
    const std::string label =
        name + " " + std::string(isa_name(scene.isa())) + " W=" + std::to_string(W);
    SCOPED_TRACE(label);
    const RaySets sets = ray_sets(scene, kTileW, kTileH, count);
    const Tally outside =
        check_packets<W>(scene, reference, sets.camera_outside, Masks::all, 7, label + " camera");
    const Tally inside = check_packets<W>(scene, reference, sets.camera_inside, Masks::all, 7,
                                          label + " camera inside");
    const Tally mixed =
        check_packets<W>(scene, reference, sets.mixed, Masks::all, 5, label + " mixed");
    const Tally partial =
        check_packets<W>(scene, reference, sets.mixed, Masks::random, 0, label + " partial");
    const Tally planes =
        check_packets<W>(scene, reference, sets.in_planes, Masks::all, 3, label + " in planes");
    // The comparisons are only meaningful if both hits and misses occur.
    EXPECT_GT(outside.hits, outside.lanes / 20);
    EXPECT_GT(inside.hits, inside.lanes / 20);
    EXPECT_GT(mixed.hits, mixed.lanes / 20);
    EXPECT_LT(mixed.hits, mixed.lanes);
    EXPECT_LT(partial.lanes, mixed.lanes);
    EXPECT_GT(planes.lanes, 0u);
}

/// Every width on every ISA this machine runs.
void check_scene(const std::string& name, const MeshView& mesh, std::size_t count) {
    const BruteForce reference(mesh);
    for (Isa isa : runnable_isas()) {
        SceneOptions options;
        options.isa = isa;
        const Scene scene(mesh, options);
        ASSERT_EQ(scene.isa(), isa);
        check_width<4>(name, scene, reference, count);
        check_width<8>(name, scene, reference, count);
        check_width<16>(name, scene, reference, count);
    }
}

void check_scene(const TestMesh& mesh, std::size_t count) {
    check_scene(mesh.name, mesh.view(), count);
}

TEST(PacketTraversal, RandomSoup) {
    check_scene(test::random_soup(4000, 31), 4096);
}
TEST(PacketTraversal, Icosphere) {
    check_scene(test::icosphere(4), 4096); // 5120 triangles, closed: every inside ray hits
}
TEST(PacketTraversal, CubeGrid) {
    check_scene(test::cube_grid(5), 4096); // planar triangles, rays along faces
}
TEST(PacketTraversal, Slivers) {
    check_scene(test::sliver_soup(1500, 32), 2048);
}
TEST(PacketTraversal, FlatScene) {
    check_scene(test::flat_soup(1000, 33), 2048);
}

TEST(PacketTraversal, RealScenes) {
    const auto path = tools::shared_scene("sponza-dabrovic.ply.gz");
    if (!path)
        GTEST_SKIP() << "sponza-dabrovic.ply.gz not found (KDPACK_SCENES_DIR); the procedural "
                     << "scenes above cover the same cases";
    const tools::Mesh mesh = tools::load_mesh(*path);
    check_scene(mesh.name, mesh.view(), 2048);
}

TEST(PacketTraversal, HitsOnlyBeforeAValidTfar) {
    // A lane that already holds a hit (valid prim_id, t = tfar) takes only strictly closer
    // hits, as Embree's tfar bound does.
    const TestMesh mesh = test::icosphere(3);
    for (Isa isa : runnable_isas()) {
        SCOPED_TRACE(isa_name(isa));
        SceneOptions options;
        options.isa = isa;
        const Scene scene(mesh.view(), options);
        RayPacket<8> rays;
        HitPacket<8> hits;
        clear_hits(hits);
        const int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
        for (int i = 0; i < 8; ++i) {
            const float angle = 0.7f * i;
            set_ray(rays, i, Ray::half_line({0, 0, 0}, {std::cos(angle), std::sin(angle), 0.3f}));
        }
        RayPacket<8> fresh = rays;
        HitPacket<8> fresh_hits = hits;
        scene.intersect(fresh, fresh_hits, valid);
        for (int i = 0; i < 8; ++i) {
            ASSERT_NE(fresh_hits.prim_id[i], kInvalidPrim);
            // Lanes 0-3: an earlier hit at half the distance is kept. Lanes 4-7: a previous
            // "hit" exactly at the true distance is kept too (strictly closer only).
            rays.tfar[i] = i < 4 ? 0.5f * fresh.tfar[i] : fresh.tfar[i];
            hits.prim_id[i] = 4242u;
        }
        RayPacket<8> traced = rays;
        HitPacket<8> traced_hits = hits;
        scene.intersect(traced, traced_hits, valid);
        for (int i = 0; i < 8; ++i) {
            EXPECT_EQ(traced.tfar[i], rays.tfar[i]);
            EXPECT_EQ(traced_hits.prim_id[i], 4242u);
        }
    }
}

} // namespace
} // namespace kdpack
