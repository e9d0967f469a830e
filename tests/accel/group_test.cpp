// Group queries (Scene::intersect/occluded on a span of packets): every lane of a group of
// W-wide packets traced together must have the closest hit of the single ray and of the
// same packet traced alone by the packet query (same t bit for bit, same prim, u, v or a
// true tie), on a sample the exhaustive reference's, and their occlusion; inactive lanes
// stay untouched bit for bit. For every ISA this CPU runs, W = 4, 8, 16, groups of one tile
// (256 rays), of a few packets and of several tiles; ray sets: coherent camera tiles from
// outside and inside (also with random partial masks, and with bad lanes: NaN and infinite
// origins, zero directions, empty windows), mixed-sign random rays, rays lying in split
// planes; all and random partial masks.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;
using test::camera_rays;
using test::Masks;
using test::poison;
using test::runnable_isas;
using test::same_closest_hit;
using test::same_lane;
using test::split_plane_rays;
using test::Tally;
using test::TestMesh;

/// Traces `rays` as groups of `group` W-wide packets (closest hit and occlusion) and checks
/// each lane against the packet query on the same packet and against single rays.
template <int W>
Tally check_groups(const Scene& scene, const BruteForce& reference, std::span<const Ray> rays,
                   std::size_t group, Masks masks, const std::string& label) {
    Tally tally;
    std::mt19937 rng(4321 + W);
    const auto fail = [&](std::size_t index, const std::string& what) {
        if (tally.failures++ < 5) ADD_FAILURE() << label << " ray " << index << ": " << what;
    };
    const std::size_t per_group = group * W;
    for (std::size_t base = 0; base < rays.size(); base += per_group) {
        const std::size_t n = std::min(per_group, rays.size() - base);
        const std::size_t packets = (n + W - 1) / W;
        std::vector<RayPacket<W>> in(packets);
        std::vector<HitPacket<W>> in_hits(packets);
        std::vector<int> valid(packets * W, 0);
        for (std::size_t m = 0; m < packets; ++m) {
            poison(in[m], in_hits[m], static_cast<std::uint32_t>(base + m));
            for (int i = 0; i < W; ++i) {
                const std::size_t k = m * W + static_cast<std::size_t>(i);
                if (k >= n || (masks == Masks::random && rng() % 3 == 0)) continue;
                valid[k] = -1;
                set_ray(in[m], i, rays[base + k]);
                in_hits[m].prim_id[i] = kInvalidPrim;
            }
        }
        std::vector<RayPacket<W>> closest = in, occluded = in;
        std::vector<HitPacket<W>> closest_hits = in_hits;
        scene.intersect<W>(std::span(closest), std::span(closest_hits), valid);
        scene.occluded<W>(std::span(occluded), valid);

        for (std::size_t m = 0; m < packets; ++m) {
            RayPacket<W> one = in[m], one_occluded = in[m];
            HitPacket<W> one_hits = in_hits[m];
            const std::span<const int, W> lanes(valid.data() + m * W, W);
            scene.intersect<W>(one, one_hits, lanes);
            scene.occluded<W>(one_occluded, lanes);
            for (int i = 0; i < W; ++i) {
                const std::size_t k = m * W + static_cast<std::size_t>(i);
                if (!valid[k]) {
                    if (!same_lane(closest[m], closest_hits[m], in[m], in_hits[m], i) ||
                        !same_lane(occluded[m], in_hits[m], in[m], in_hits[m], i))
                        fail(base + k, "inactive lane was written");
                    continue;
                }
                ++tally.lanes;
                const Ray& ray = rays[base + k];
                Ray single_ray = ray;
                Hit single;
                scene.intersect(single_ray, single);
                const Hit got = hit_at(closest[m], closest_hits[m], i);
                tally.hits += got.valid();
                // The same closest hit as the packet query and the single ray (a true tie may
                // pick another triangle at the same t).
                if (!same_closest_hit(reference, ray, got, single) ||
                    !same_closest_hit(reference, ray, got, hit_at(one, one_hits, i)) ||
                    closest_hits[m].geom_id[i] != (got.valid() ? 0u : in_hits[m].geom_id[i]))
                    fail(base + k, "closest hit t=" + std::to_string(got.t) +
                                       " prim=" + std::to_string(got.prim) +
                                       ", single t=" + std::to_string(single.t) +
                                       " prim=" + std::to_string(single.prim));
                if (k % 7 == 0 && got.valid()) {
                    const Hit expected = reference.closest(ray);
                    const float tol = 1e-5f * (std::fabs(expected.t) + 1e-3f);
                    if (!expected.valid() || std::fabs(got.t - expected.t) > tol ||
                        !(got.prim == expected.prim ||
                          test::hits_at(reference, got.prim, ray, got.t)))
                        fail(base + k, "closest hit t=" + std::to_string(got.t) +
                                           ", brute force t=" + std::to_string(expected.t));
                }
                const bool is_occluded = occluded[m].tfar[i] == -kInfinity;
                if (is_occluded != scene.occluded(ray) ||
                    is_occluded != (one_occluded.tfar[i] == -kInfinity) ||
                    is_occluded != got.valid())
                    fail(base + k, "occlusion differs from the single ray or the packet");
            }
        }
    }
    EXPECT_EQ(tally.failures, 0u) << label << ": " << tally.failures << " failures in "
                                  << tally.lanes << " lanes";
    return tally;
}

/// `rays` with every 5th ray spoiled (test::spoil: NaN and infinite origins and empty windows
/// keep the octant; zero directions are dropped before the octant test): those lanes must
/// miss inside groups that stay sign-coherent, so the group traversal sees them.
std::vector<Ray> with_bad_lanes(std::vector<Ray> rays) {
    for (std::size_t i = 3; i < rays.size(); i += 5)
        test::spoil(rays[i], i);
    return rays;
}

template <int W>
void check_width(const std::string& name, const Scene& scene, const BruteForce& reference) {
    const std::string label =
        name + " " + std::string(isa_name(scene.isa())) + " W=" + std::to_string(W);
    SCOPED_TRACE(label);
    const Box3 box = scene.bounds();
    const Point3 center = box.center();
    const float radius = length(box.diagonal());
    const std::vector<Ray> outside =
        camera_rays(center + Vec3{0.4f, 0.5f, 1.1f} * radius, center, 16, 16, 4);
    const std::vector<Ray> inside = camera_rays(center + Vec3{0.01f, -0.02f, 0.03f} * radius,
                                                center + Vec3{1, 0.2f, 0.1f}, 16, 16, 4);
    const std::vector<Ray> bad = with_bad_lanes(outside);
    const std::vector<Ray> mixed = test::random_rays(box, 2048, 91);
    const std::vector<Ray> planes = split_plane_rays(scene, 512, 92, 8);
    const std::size_t tile = 256 / W;
    for (const std::size_t group : {tile, std::size_t{3}, 3 * tile + 1}) {
        const std::string g = " group " + std::to_string(group);
        const Tally a =
            check_groups<W>(scene, reference, outside, group, Masks::all, label + " camera" + g);
        const Tally b = check_groups<W>(scene, reference, inside, group, Masks::all,
                                        label + " camera inside" + g);
        const Tally c =
            check_groups<W>(scene, reference, mixed, group, Masks::all, label + " mixed" + g);
        const Tally d =
            check_groups<W>(scene, reference, mixed, group, Masks::random, label + " partial" + g);
        const Tally e =
            check_groups<W>(scene, reference, planes, group, Masks::all, label + " planes" + g);
        const Tally f = check_groups<W>(scene, reference, outside, group, Masks::random,
                                        label + " camera partial" + g);
        const Tally h = check_groups<W>(scene, reference, bad, group, Masks::all,
                                        label + " camera bad lanes" + g);
        // The comparisons are only meaningful if both hits and misses occur.
        EXPECT_GT(a.hits, a.lanes / 20);
        EXPECT_GT(b.hits, b.lanes / 20);
        EXPECT_GT(c.hits, c.lanes / 20);
        EXPECT_LT(c.hits, c.lanes);
        EXPECT_LT(d.lanes, c.lanes);
        EXPECT_GT(e.lanes, 0u);
        EXPECT_LT(f.lanes, a.lanes);
        EXPECT_GT(f.hits, f.lanes / 20);
        EXPECT_GT(h.hits, h.lanes / 20);
        EXPECT_LT(h.hits, a.hits); // the bad lanes that replaced hits miss
    }
}

void check_scene(const std::string& name, const MeshView& mesh) {
    const BruteForce reference(mesh);
    for (Isa isa : runnable_isas()) {
        const Scene scene = test::scene_with_isa(mesh, isa);
        check_width<4>(name, scene, reference);
        check_width<8>(name, scene, reference);
        check_width<16>(name, scene, reference);
    }
}

TEST(GroupTraversal, RandomSoup) {
    const TestMesh mesh = test::random_soup(4000, 41);
    check_scene(mesh.name, mesh.view());
}
TEST(GroupTraversal, Icosphere) {
    const TestMesh mesh = test::icosphere(4);
    check_scene(mesh.name, mesh.view());
}
TEST(GroupTraversal, CubeGrid) {
    const TestMesh mesh = test::cube_grid(5); // planar triangles, rays along faces
    check_scene(mesh.name, mesh.view());
}

TEST(GroupTraversal, RealScene) {
    const auto path = tools::shared_scene("sponza-dabrovic.ply.gz");
    if (!path)
        GTEST_SKIP() << "sponza-dabrovic.ply.gz not found (KDPACK_SCENES_DIR); the procedural "
                     << "scenes above cover the same cases";
    const tools::Mesh mesh = tools::load_mesh(*path);
    check_scene(mesh.name, mesh.view());
}

TEST(GroupTraversal, RejectsMismatchedSizes) {
    const TestMesh mesh = test::icosphere(1);
    const Scene scene(mesh.view());
    std::vector<RayPacket<8>> rays(2);
    std::vector<HitPacket<8>> hits(1);
    std::vector<int> valid(16, -1), short_valid(15, -1);
    EXPECT_THROW(scene.intersect<8>(std::span(rays), std::span(hits), valid), Error);
    hits.resize(2);
    EXPECT_THROW(scene.intersect<8>(std::span(rays), std::span(hits), short_valid), Error);
    EXPECT_THROW(scene.occluded<8>(std::span(rays), short_valid), Error);
    for (RayPacket<8>& r : rays)
        for (int i = 0; i < 8; ++i)
            set_ray(r, i, Ray::half_line({0, 0, 0}, {1, 0, 0}));
    for (HitPacket<8>& h : hits)
        clear_hits(h);
    EXPECT_NO_THROW(scene.intersect<8>(std::span(rays), std::span(hits), valid));
}

} // namespace
} // namespace kdpack
