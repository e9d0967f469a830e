// Scenes of several geometries (Scene(std::span<const SceneGeometry>)): every query form (single
// rays, packets of 4/8/16 on every ISA, groups coherent and incoherent, streams; closest and
// any-hit; projection and watertight tests) reports the geom_id and prim_id of the geometry
// hit and Embree's geometric normal, as brute force over the separate meshes says; geometry
// masks cull as Embree's do; the default masks give the one-geometry results; bad geometry
// lists are clear errors naming the geometry. Also the rounding of the reconstructed normal.
#include <array>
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
#include "kdpack/triangle_accel.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;
using test::TestMesh;

/// Embree's normal of triangle (a, b, c) as kdpack reconstructs it from the precomputed terms.
Vec3 reconstructed_normal(Point3 a, Point3 b, Point3 c) {
    const auto terms = precompute_triangle(a, b, c, 0);
    EXPECT_TRUE(terms.has_value());
    return terms ? geometric_normal(*terms, normal_k(a, b, c)) : Vec3{};
}

/// (b - a) x (c - a) in double.
std::array<double, 3> exact_normal(Point3 a, Point3 b, Point3 c) {
    const double e1[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
    const double e2[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
    return {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0]};
}

TEST(GeometricNormal, WithinThreeRoundingsOfTheExactCrossProduct) {
    // Well-shaped, sliver, far-from-origin and tiny triangles.
    std::vector<TestMesh> meshes = {test::random_soup(2000, 5), test::sliver_soup(2000, 6),
                                    test::flat_soup(500, 7)};
    TestMesh far = test::random_soup(500, 8), tiny = test::random_soup(500, 9);
    for (float& p : far.positions)
        p = p * 10.0f + 1e5f;
    for (float& p : tiny.positions)
        p *= 1e-12f;
    meshes.push_back(far);
    meshes.push_back(tiny);
    std::size_t checked = 0;
    for (const TestMesh& mesh : meshes) {
        const MeshView view = mesh.view();
        for (std::size_t tri = 0; tri < view.triangle_count(); ++tri) {
            const Point3 a = view.corner(tri, 0), b = view.corner(tri, 1), c = view.corner(tri, 2);
            if (!precompute_triangle(a, b, c, 0)) continue;
            const Vec3 ng = reconstructed_normal(a, b, c);
            const std::array<double, 3> exact = exact_normal(a, b, c);
            for (int axis = 0; axis < 3; ++axis) {
                // n_k, n_u (or n_v) and their product each round once; the double cross
                // product is exact up to a double rounding, far below float's.
                const double bound = 3.0 * std::ldexp(1.0, -24) * std::fabs(exact[axis]) +
                                     double(std::numeric_limits<float>::denorm_min());
                ASSERT_LE(std::fabs(double(ng[axis]) - exact[axis]), bound)
                    << mesh.name << " triangle " << tri << " axis " << axis;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 4000u);
}

TEST(GeometricNormal, MatchesTheFloatCrossProductOfWellShapedTriangles) {
    // What Embree computes in float: the same direction up to float rounding of the edges.
    const TestMesh mesh = test::random_soup(2000, 11);
    const MeshView view = mesh.view();
    for (std::size_t tri = 0; tri < view.triangle_count(); ++tri) {
        const Point3 a = view.corner(tri, 0), b = view.corner(tri, 1), c = view.corner(tri, 2);
        const Vec3 e1 = b - a, e2 = c - a, embree = cross(e1, e2);
        // Only triangles whose normal is not a cancellation of much larger products.
        if (!(length(embree) > 0.05f * length(e1) * length(e2))) continue;
        const Vec3 ours = reconstructed_normal(a, b, c);
        EXPECT_LE(length(normalize(ours) - normalize(embree)), 1e-5f) << "triangle " << tri;
        EXPECT_NEAR(length(ours) / length(embree), 1.0f, 1e-5f) << "triangle " << tri;
    }
}

TEST(GeometricNormal, FollowsTheIndexOrder) {
    TestMesh mesh;
    mesh.add_triangle({0, 0, 0}, {2, 0, 0}, {0, 3, 0}); // counter-clockwise from +z
    mesh.add_triangle({0, 0, 1}, {0, 3, 1}, {2, 0, 1}); // clockwise
    const Scene scene(mesh.view());
    Ray down = Ray::half_line({0.5f, 0.5f, 5.0f}, {0, 0, -1});
    Hit hit;
    ASSERT_TRUE(scene.intersect(down, hit));
    EXPECT_EQ(hit.prim, 1u);
    EXPECT_EQ(hit.Ng, (Vec3{0, 0, -6}));
    Ray up = Ray::half_line({0.5f, 0.5f, -5.0f}, {0, 0, 1});
    ASSERT_TRUE(scene.intersect(up, hit));
    EXPECT_EQ(hit.prim, 0u);
    EXPECT_EQ(hit.geom, 0u);
    EXPECT_EQ(hit.Ng, (Vec3{0, 0, 6}));
}

/// Three overlapping meshes (two soups with their own vertices, a sphere with shared ones)
/// and brute force over each.
struct ThreeMeshes {
    std::vector<TestMesh> meshes;
    std::vector<BruteForce> brute;

    ThreeMeshes() {
        meshes = {test::random_soup(400, 21), test::icosphere(2), test::random_soup(300, 22)};
        for (float& p : meshes[1].positions)
            p = 0.5f + 0.3f * p;
        for (const TestMesh& m : meshes)
            brute.emplace_back(m.view());
    }
    std::vector<SceneGeometry> geometries(std::array<std::uint32_t, 3> masks = {
                                              0xffffffffu, 0xffffffffu, 0xffffffffu}) const {
        std::vector<SceneGeometry> list;
        for (std::size_t g = 0; g < meshes.size(); ++g)
            list.push_back({meshes[g].view(), masks[g]});
        return list;
    }
    Vec3 normal(std::uint32_t geom, std::uint32_t prim) const {
        const MeshView view = meshes[geom].view();
        return reconstructed_normal(view.corner(prim, 0), view.corner(prim, 1),
                                    view.corner(prim, 2));
    }
};

/// What brute force over the geometries a ray's mask admits says about one ray.
struct Expected {
    Hit hit;
    bool any = false;
};

std::vector<Expected> brute_force(const ThreeMeshes& scene, std::span<const Ray> rays,
                                  const std::vector<SceneGeometry>& geometries, bool masked) {
    std::vector<Expected> out(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        for (std::uint32_t g = 0; g < geometries.size(); ++g) {
            if (masked && (rays[i].mask & geometries[g].mask) == 0) continue;
            const Hit h = scene.brute[g].closest(rays[i]);
            out[i].any = out[i].any || scene.brute[g].any(rays[i]);
            if (h.valid() && h.t < out[i].hit.t) {
                out[i].hit = h;
                out[i].hit.geom = g;
            }
        }
        if (out[i].hit.valid()) out[i].hit.Ng = scene.normal(out[i].hit.geom, out[i].hit.prim);
    }
    return out;
}

/// Mixed random rays and camera tiles (coherent groups), with the ray masks `ray_masks` in turn.
std::vector<Ray> test_rays(std::span<const std::uint32_t> ray_masks) {
    std::vector<Ray> rays = test::random_rays({{0, 0, 0}, {1, 1, 1}}, 1500, 31);
    const std::vector<Ray> camera =
        test::camera_rays({0.4f, 0.6f, -2.0f}, {0.5f, 0.5f, 0.5f}, 8, 8, 4);
    rays.insert(rays.end(), camera.begin(), camera.end());
    for (std::size_t i = 0; i < rays.size(); ++i)
        rays[i].mask = ray_masks[i % ray_masks.size()];
    return rays;
}

/// One query form's answers: the closest hit and the occlusion of every ray.
struct Answers {
    std::string form;
    std::vector<Hit> hits;
    std::vector<bool> occluded;
};

template <int W>
Answers packet_answers(const Scene& scene, std::span<const Ray> rays, bool group,
                       Coherence coherence) {
    const std::size_t packets = (rays.size() + W - 1) / W;
    std::vector<RayPacket<W>> closest(packets), shadow(packets);
    std::vector<HitPacket<W>> hits(packets);
    std::vector<int> valid(packets * W, 0);
    for (std::size_t m = 0; m < packets; ++m) {
        clear_hits(hits[m]);
        for (int i = 0; i < W; ++i) {
            const std::size_t r = m * W + i;
            set_ray(closest[m], i, r < rays.size() ? rays[r] : Ray{});
            valid[r] = r < rays.size() ? -1 : 0;
        }
    }
    shadow = closest;
    const QueryContext context{nullptr, coherence};
    if (group) {
        scene.intersect<W>(std::span(closest), std::span(hits), valid, context);
        scene.occluded<W>(std::span(shadow), valid, context);
    } else {
        for (std::size_t m = 0; m < packets; ++m) {
            const std::span<const int, W> lanes(valid.data() + m * W, W);
            scene.intersect<W>(closest[m], hits[m], lanes, context);
            scene.occluded<W>(shadow[m], lanes, context);
        }
    }
    Answers out;
    out.form = (group ? (coherence == Coherence::coherent ? "coherent group of " : "group of ")
                      : "packet of ") +
               std::to_string(W);
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const std::size_t m = r / W;
        const int i = static_cast<int>(r % W);
        out.hits.push_back(hits[m].prim_id[i] == kInvalidPrim ? Hit{}
                                                              : hit_at(closest[m], hits[m], i));
        out.occluded.push_back(shadow[m].tfar[i] == -kInfinity);
    }
    return out;
}

/// Every query form's answers on `scene`.
std::vector<Answers> all_answers(const Scene& scene, std::span<const Ray> rays) {
    std::vector<Answers> out;
    Answers single{"single ray", {}, {}};
    for (const Ray& ray : rays) {
        Ray traced = ray;
        Hit hit;
        scene.intersect(traced, hit);
        single.hits.push_back(hit);
        single.occluded.push_back(scene.occluded(ray));
    }
    out.push_back(single);
    for (const bool group : {false, true}) {
        for (const Coherence c : {Coherence::coherent, Coherence::incoherent}) {
            if (!group && c == Coherence::incoherent) continue;
            out.push_back(packet_answers<4>(scene, rays, group, c));
            out.push_back(packet_answers<8>(scene, rays, group, c));
            out.push_back(packet_answers<16>(scene, rays, group, c));
        }
    }
    Answers stream{"stream", std::vector<Hit>(rays.size()), {}};
    std::vector<std::uint8_t> occluded(rays.size());
    scene.intersect(rays, stream.hits);
    scene.occluded(rays, occluded);
    for (const std::uint8_t o : occluded)
        stream.occluded.push_back(o != 0);
    out.push_back(stream);
    return out;
}

/// Checks every answer against brute force: the same occlusion, hit or miss, t within the
/// traversal tests' tolerance, and the same (geom, prim) or another triangle of an admitted
/// geometry hit at that t; and the hit triangle's own normal. Returns the number of hits.
std::size_t expect_brute_force(const ThreeMeshes& meshes, const std::vector<SceneGeometry>& list,
                               bool masked, std::span<const Ray> rays,
                               const std::vector<Expected>& expected, const Answers& answers,
                               const std::string& label) {
    std::size_t failures = 0, hits = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit& got = answers.hits[i];
        const Hit& want = expected[i].hit;
        bool ok = answers.occluded[i] == expected[i].any && got.valid() == want.valid();
        if (ok && got.valid()) {
            ++hits;
            const float tol = 1e-5f * (std::fabs(want.t) + 1e-3f);
            ok = std::fabs(got.t - want.t) <= tol && got.geom < list.size() &&
                 (!masked || (rays[i].mask & list[got.geom].mask) != 0);
            if (ok && (got.geom != want.geom || got.prim != want.prim)) {
                const PrecomputedTriangle* own = meshes.brute[got.geom].find(got.prim);
                Hit own_hit;
                ok = own != nullptr && intersect(*own, rays[i], own_hit) &&
                     std::fabs(own_hit.t - got.t) <= tol;
            }
            ok = ok && got.Ng == meshes.normal(got.geom, got.prim);
        }
        if (!ok && failures++ < 5)
            ADD_FAILURE() << label << ", " << answers.form << ", ray " << i << ": got t=" << got.t
                          << " geom=" << got.geom << " prim=" << got.prim << " Ng=(" << got.Ng.x
                          << "," << got.Ng.y << "," << got.Ng.z
                          << ") occluded=" << answers.occluded[i] << "; brute force t=" << want.t
                          << " geom=" << want.geom << " prim=" << want.prim
                          << " any=" << expected[i].any;
    }
    EXPECT_EQ(failures, 0u) << label << ", " << answers.form;
    return hits;
}

/// Every ISA, both triangle tests: every query form against brute force.
void expect_all_forms(const ThreeMeshes& meshes, const std::vector<SceneGeometry>& list,
                      bool masked, std::span<const Ray> rays, const std::string& label) {
    const std::vector<Expected> expected = brute_force(meshes, rays, list, masked);
    for (const Isa isa : test::runnable_isas()) {
        for (const bool watertight : {false, true}) {
            SceneOptions options;
            options.isa = isa;
            options.watertight = watertight;
            const Scene scene(list, options);
            const std::string where = label + ", " + std::string(isa_name(isa)) +
                                      (watertight ? ", watertight" : ", projection");
            for (const Answers& answers : all_answers(scene, rays))
                EXPECT_GT(expect_brute_force(meshes, list, masked, rays, expected, answers, where),
                          rays.size() / 8)
                    << where << ", " << answers.form;
        }
    }
}

TEST(SceneGeometries, EveryQueryReportsGeometryPrimitiveAndNormal) {
    const ThreeMeshes meshes;
    // Ray masks are not read while every geometry has the default mask (0 included).
    const std::uint32_t ray_masks[] = {0xffffffffu, 0u, 1u};
    const std::vector<Ray> rays = test_rays(ray_masks);
    expect_all_forms(meshes, meshes.geometries(), false, rays, "default masks");
}

TEST(SceneGeometries, MasksCullGeometries) {
    const ThreeMeshes meshes;
    const std::uint32_t ray_masks[] = {0xffffffffu, 1u, 2u, 4u, 3u, 5u, 6u, 0u, 8u};
    const std::vector<Ray> rays = test_rays(ray_masks);
    expect_all_forms(meshes, meshes.geometries({1u, 2u, 4u}), true, rays, "masks 1, 2, 4");
}

TEST(SceneGeometries, MaskedTraversalWithAdmittingMasksEqualsUnmaskedOne) {
    // The masked instantiation (a non-default geometry mask) must find bit for bit what the
    // unmasked one finds when every ray's mask admits every geometry.
    const ThreeMeshes meshes;
    const std::uint32_t ray_masks[] = {0xffffffffu, 0x80000001u};
    const std::vector<Ray> rays = test_rays(ray_masks);
    for (const Isa isa : test::runnable_isas()) {
        SceneOptions options;
        options.isa = isa;
        const Scene plain(meshes.geometries(), options);
        const Scene masked(meshes.geometries({0xffffffffu, 1u, 0x80000000u}), options);
        const std::vector<Answers> a = all_answers(plain, rays), b = all_answers(masked, rays);
        for (std::size_t f = 0; f < a.size(); ++f)
            for (std::size_t i = 0; i < rays.size(); ++i)
                ASSERT_TRUE(
                    a[f].hits[i].t == b[f].hits[i].t && a[f].hits[i].geom == b[f].hits[i].geom &&
                    a[f].hits[i].prim == b[f].hits[i].prim && a[f].hits[i].Ng == b[f].hits[i].Ng &&
                    a[f].occluded[i] == b[f].occluded[i])
                    << isa_name(isa) << ", " << a[f].form << ", ray " << i;
    }
}

TEST(SceneGeometries, DefaultMasksGiveTheOneGeometryResults) {
    const ThreeMeshes meshes;
    TestMesh joined;
    std::uint32_t starts[3];
    for (std::size_t g = 0; g < 3; ++g) {
        starts[g] = static_cast<std::uint32_t>(joined.triangle_count());
        const auto offset = static_cast<std::uint32_t>(joined.positions.size() / 3);
        joined.positions.insert(joined.positions.end(), meshes.meshes[g].positions.begin(),
                                meshes.meshes[g].positions.end());
        for (const std::uint32_t v : meshes.meshes[g].indices)
            joined.indices.push_back(v + offset);
    }
    const std::uint32_t ray_masks[] = {0xffffffffu};
    const std::vector<Ray> rays = test_rays(ray_masks);
    const std::vector<Answers> one = all_answers(Scene(joined.view()), rays);
    const std::vector<Answers> three = all_answers(Scene(meshes.geometries()), rays);
    std::size_t hits = 0;
    for (std::size_t f = 0; f < one.size(); ++f)
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const Hit &a = one[f].hits[i], &b = three[f].hits[i];
            hits += a.valid();
            ASSERT_TRUE(a.t == b.t && a.u == b.u && a.v == b.v && a.Ng == b.Ng &&
                        one[f].occluded[i] == three[f].occluded[i] &&
                        (a.valid() ? a.geom == 0 && b.geom < 3 && a.prim == starts[b.geom] + b.prim
                                   : a.geom == b.geom && a.prim == b.prim))
                << one[f].form << ", ray " << i;
        }
    EXPECT_GT(hits, rays.size());
}

TEST(SceneGeometries, AnEmptyListIsTheEmptyScene) {
    const Scene scene(std::span<const SceneGeometry>{});
    Ray ray = Ray::line({0.5f, 0.5f, 0.5f}, {1, 0, 0});
    Hit hit;
    EXPECT_FALSE(scene.intersect(ray, hit));
    EXPECT_FALSE(scene.occluded(ray));
    EXPECT_EQ(scene.report().triangles.input, 0u);
    std::string message;
    EXPECT_EQ(test::error_code_of([&] { scene.save("/nonexistent/never_written"); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("no geometry"), std::string::npos) << message;
}

TEST(SceneGeometries, AnEmptyMeshIsAGeometryNeverHit) {
    TestMesh a, c;
    a.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    c.add_triangle({0, 0, 2}, {1, 0, 2}, {0, 1, 2});
    c.add_triangle({0, 0, 3}, {1, 0, 3}, {0, 1, 3});
    const std::vector<SceneGeometry> list = {{a.view()}, {MeshView{}}, {c.view()}};
    const Scene scene(list);
    Ray ray = Ray::half_line({0.25f, 0.25f, 5.0f}, {0, 0, -1});
    Hit hit;
    ASSERT_TRUE(scene.intersect(ray, hit));
    EXPECT_EQ(hit.geom, 2u);
    EXPECT_EQ(hit.prim, 1u);
    EXPECT_EQ(hit.t, 2.0f);
}

TEST(SceneGeometries, BadMeshesAreErrorsNamingTheGeometry) {
    TestMesh good, bad;
    good.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    bad.add_triangle({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
    bad.indices[1] = 3; // one past its own three vertices (but not past the others' total)
    std::string message;
    const std::vector<SceneGeometry> index_list = {{good.view()}, {bad.view()}, {good.view()}};
    EXPECT_EQ(test::error_code_of([&] { Scene scene(index_list); }, &message),
              ErrorCode::invalid_mesh);
    EXPECT_NE(message.find("geometry 1:"), std::string::npos) << message;

    const std::vector<float> short_positions = {0, 0, 0, 1, 0};
    const std::vector<std::uint32_t> indices = {0, 0, 0};
    const std::vector<SceneGeometry> length_list = {
        {good.view()}, {good.view()}, {MeshView{short_positions, indices}}};
    EXPECT_EQ(test::error_code_of([&] { Scene scene(length_list); }, &message),
              ErrorCode::invalid_mesh);
    EXPECT_NE(message.find("geometry 2:"), std::string::npos) << message;

    TestMesh nan_mesh = good;
    nan_mesh.positions[4] = std::numeric_limits<float>::quiet_NaN();
    const std::vector<SceneGeometry> nan_list = {{good.view()}, {nan_mesh.view()}};
    SceneOptions strict;
    strict.strict = true;
    EXPECT_EQ(test::error_code_of([&] { Scene scene(nan_list, strict); }, &message),
              ErrorCode::invalid_mesh);
    EXPECT_NE(message.find("geometry 1:"), std::string::npos) << message;
    EXPECT_NO_THROW(Scene scene(nan_list)); // skipped and counted without strict
}

TEST(SceneGeometries, OnlyOneUnmaskedGeometryCanBeSaved) {
    const ThreeMeshes meshes;
    std::string message;
    EXPECT_EQ(test::error_code_of([&] { Scene(meshes.geometries()).save("/tmp/never"); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("3 geometries"), std::string::npos) << message;
    const std::vector<SceneGeometry> masked = {{meshes.meshes[0].view(), 1u}};
    EXPECT_EQ(test::error_code_of([&] { Scene(masked).save("/tmp/never"); }, &message),
              ErrorCode::invalid_argument);
    EXPECT_NE(message.find("mask"), std::string::npos) << message;
}

} // namespace
} // namespace kdpack
