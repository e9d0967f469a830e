// Frustum culling of leaf triangles in the group traversal (traversal/frustum_cull.hpp): groups
// whose rays share one origin skip the triangles no ray of theirs can hit, and must still give
// every lane the answer of its packet traced alone (which culls nothing). Checked where the
// cull's rounding margin matters most: groups aimed exactly at the vertices and edges of
// triangles, on a mesh at the origin and on small triangles far from it; and the cull must
// actually happen for camera tiles and never for groups without a common origin.
#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/scene.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;
using test::TestMesh;

/// `mesh` scaled by `scale` and moved by `offset`.
TestMesh placed(TestMesh mesh, float scale, Vec3 offset) {
    for (std::size_t i = 0; i < mesh.positions.size(); i += 3) {
        mesh.positions[i] = mesh.positions[i] * scale + offset.x;
        mesh.positions[i + 1] = mesh.positions[i + 1] * scale + offset.y;
        mesh.positions[i + 2] = mesh.positions[i + 2] * scale + offset.z;
    }
    mesh.name += " placed";
    return mesh;
}

/// Groups of kGroupRays rays from `eye`, each group aimed at the vertices, edge points and
/// centroids of a run of consecutive triangles (neighbours in an icosphere's order), so that
/// the corners of its frustum lie on triangle edges.
std::vector<Ray> edge_aimed_rays(const MeshView& mesh, Point3 eye, std::uint32_t seed) {
    std::vector<Ray> rays;
    std::mt19937 rng(seed);
    const std::size_t triangles = mesh.triangle_count();
    for (int group = 0; group < 24; ++group) {
        std::size_t t = rng() % triangles;
        const std::size_t first = rays.size();
        while (rays.size() < first + kGroupRays) {
            const Point3 a = mesh.vertex(mesh.indices[3 * t]);
            const Point3 b = mesh.vertex(mesh.indices[3 * t + 1]);
            const Point3 c = mesh.vertex(mesh.indices[3 * t + 2]);
            for (const Point3 p : {a, b, c, a + (b - a) * 0.5f, b + (c - b) * 0.5f,
                                   a + ((b - a) + (c - a)) * (1.0f / 3.0f)})
                if (rays.size() < first + kGroupRays) rays.push_back(Ray::half_line(eye, p - eye));
            t = (t + 1) % triangles;
        }
    }
    return rays;
}

/// The counters of the group queries and of the same packets traced alone.
struct Counted {
    TraversalStats groups, packets;
};

/// Traces `rays` as groups of kGroupRays / W packets and as single packets; every lane must
/// agree (closest hit: same t bit for bit and same hit, or a true tie; occlusion).
template <int W>
Counted check_against_packets(const Scene& scene, const BruteForce& reference,
                              std::span<const Ray> rays, const std::string& label) {
    constexpr std::size_t kPackets = kGroupRays / W;
    Counted counted;
    const QueryContext counting{&counted.groups}, counting_packets{&counted.packets};
    std::size_t failures = 0, hits = 0;
    for (std::size_t base = 0; base + kGroupRays <= rays.size(); base += kGroupRays) {
        std::vector<RayPacket<W>> group(kPackets), occluded;
        std::vector<HitPacket<W>> group_hits(kPackets);
        const std::vector<int> valid(kGroupRays, -1);
        for (std::size_t m = 0; m < kPackets; ++m) {
            clear_hits(group_hits[m]);
            for (int i = 0; i < W; ++i)
                set_ray(group[m], i, rays[base + m * W + static_cast<std::size_t>(i)]);
        }
        occluded = group;
        const std::vector<RayPacket<W>> in = group;
        scene.intersect<W>(std::span(group), std::span(group_hits), valid, counting);
        scene.occluded<W>(std::span(occluded), valid, counting);
        for (std::size_t m = 0; m < kPackets; ++m) {
            RayPacket<W> one = in[m], one_occluded = in[m];
            HitPacket<W> one_hits;
            clear_hits(one_hits);
            const std::span<const int, W> lanes(valid.data(), W);
            scene.intersect<W>(one, one_hits, lanes, counting_packets);
            scene.occluded<W>(one_occluded, lanes, counting_packets);
            for (int i = 0; i < W; ++i) {
                const Ray& ray = rays[base + m * W + static_cast<std::size_t>(i)];
                const Hit got = hit_at(group[m], group_hits[m], i);
                hits += got.valid();
                const bool agree =
                    test::same_closest_hit(reference, ray, got, hit_at(one, one_hits, i)) &&
                    (occluded[m].tfar[i] == -kInfinity) == (one_occluded.tfar[i] == -kInfinity);
                if (!agree && failures++ < 5)
                    ADD_FAILURE() << label << " ray " << base + m * W + i << ": group t=" << got.t
                                  << " prim=" << got.prim << ", packet t=" << one.tfar[i]
                                  << " prim=" << one_hits.prim_id[i];
            }
        }
    }
    EXPECT_EQ(failures, 0u) << label;
    EXPECT_GT(hits, rays.size() / 4) << label << ": the rays must mostly hit to test anything";
    return counted;
}

template <int W>
void check_scene(const TestMesh& mesh, bool expect_culls) {
    const BruteForce reference(mesh.view());
    for (Isa isa : test::runnable_isas()) {
        const Scene scene = test::scene_with_isa(mesh.view(), isa);
        const std::string label =
            mesh.name + " " + std::string(isa_name(isa)) + " W=" + std::to_string(W);
        SCOPED_TRACE(label);
        const Box3 box = scene.bounds();
        const float radius = length(box.diagonal());
        // Close enough that the sphere fills most of the camera's view.
        const Point3 eye = box.center() + normalize(Vec3{0.9f, 0.7f, 1.3f}) * (0.6f * radius);
        const std::vector<Ray> aimed = edge_aimed_rays(mesh.view(), eye, 7 + W);
        check_against_packets<W>(scene, reference, aimed, label);
        const std::vector<Ray> camera = test::camera_rays(eye, box.center(), 8, 8, 16);
        const Counted camera_stats =
            check_against_packets<W>(scene, reference, camera, label + " camera");
        // A camera tile's group culls the leaf triangles outside its frustum, so its rays test
        // fewer triangles than the same rays do packet by packet, which cull nothing. (The
        // scalar ISA traces lane by lane and has no groups; far from the origin the margin
        // grows with the coordinates and the cull may give up.)
        EXPECT_EQ(camera_stats.packets.culled_triangles, 0u) << label;
        if (expect_culls && isa != Isa::scalar) {
            EXPECT_GT(camera_stats.groups.culled_triangles, 0u) << label;
            EXPECT_LT(camera_stats.groups.lane_triangle_tests,
                      camera_stats.packets.lane_triangle_tests)
                << label;
        }
        // Rays from many origins form no frustum: nothing is culled.
        std::vector<Ray> scattered = camera;
        for (std::size_t i = 0; i < scattered.size(); ++i)
            scattered[i].origin = scattered[i].origin + Vec3{0, 0, 1e-3f * radius * (i % 5)};
        const Counted scattered_stats =
            check_against_packets<W>(scene, reference, scattered, label + " scattered");
        EXPECT_EQ(scattered_stats.groups.culled_triangles, 0u) << label;
    }
}

TEST(FrustumCull, AgreesWithPacketsAtTheOrigin) {
    const TestMesh mesh = test::icosphere(4);
    check_scene<4>(mesh, true);
    check_scene<8>(mesh, true);
    check_scene<16>(mesh, true);
}

TEST(FrustumCull, AgreesWithPacketsForSmallTrianglesAwayFromTheOrigin) {
    // Triangles about 2e-3 across at coordinates near 10 (rounding a few thousandths of a
    // triangle: the cull's margin decides at the aimed edges) and near 1e4 (a float ulp there
    // is half a triangle).
    const TestMesh near = placed(test::icosphere(4), 0.05f, Vec3{10.0f, -3.0f, 7.0f});
    check_scene<4>(near, true);
    check_scene<8>(near, true);
    check_scene<16>(near, true);
    const TestMesh far = placed(test::icosphere(4), 0.05f, Vec3{1.0e4f, -3.0e3f, 7.0e3f});
    check_scene<4>(far, false);
    check_scene<8>(far, false);
    check_scene<16>(far, false);
}

TEST(FrustumCull, WatertightModeCullsNothing) {
    const TestMesh mesh = test::icosphere(3);
    SceneOptions options;
    options.watertight = true;
    const Scene scene(mesh.view(), options);
    const Box3 box = scene.bounds();
    const float radius = length(box.diagonal());
    const std::vector<Ray> camera =
        test::camera_rays(box.center() + Vec3{0.9f, 0.7f, 1.3f} * radius, box.center(), 8, 8, 4);
    TraversalStats stats;
    std::vector<RayPacket<16>> rays(camera.size() / 16);
    std::vector<HitPacket<16>> hits(rays.size());
    for (std::size_t m = 0; m < rays.size(); ++m) {
        clear_hits(hits[m]);
        for (int i = 0; i < 16; ++i)
            set_ray(rays[m], i, camera[m * 16 + static_cast<std::size_t>(i)]);
    }
    const std::vector<int> valid(camera.size(), -1);
    scene.intersect<16>(std::span(rays), std::span(hits), valid, QueryContext{&stats});
    EXPECT_GT(stats.triangle_tests, 0u);
    EXPECT_EQ(stats.culled_triangles, 0u);
}

} // namespace
} // namespace kdpack
