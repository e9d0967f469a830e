// Camera rays (centre ray on the view axis, corners at the field of view, row-major order),
// the view table and --camera parsing; secondary workloads (counts, origins offset to the
// incoming side, cosine distribution, determinism).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kdpack/error.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/random.hpp"
#include "kdpack_tools/workloads.hpp"

namespace kdpack::tools {
namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

TEST(Camera, CentreRayIsTheViewAxisAndEdgesSpanTheFov) {
    const View view{{1, 2, 3}, {1, 2, -7}, 60.0f};
    const PinholeCamera camera(view, 2.0f);
    const Ray centre = camera.ray(0.5f, 0.5f);
    EXPECT_EQ(centre.origin, (Point3{1, 2, 3}));
    EXPECT_NEAR(centre.direction.z, -1.0f, 1e-6f);
    EXPECT_EQ(centre.tmin, 0.0f);
    EXPECT_EQ(centre.tmax, kInfinity);
    // Top edge centre: 30 degrees up; right edge centre: atan(2 tan 30) to the right (+x).
    const Vec3 top = camera.ray(0.5f, 0.0f).direction;
    EXPECT_NEAR(std::atan2(top.y, -top.z), 30.0f * kDegree, 1e-5f);
    const Vec3 right = camera.ray(1.0f, 0.5f).direction;
    EXPECT_NEAR(std::atan2(right.x, -right.z), std::atan(2.0f * std::tan(30.0f * kDegree)), 1e-5f);
    EXPECT_NEAR(length(right), 1.0f, 1e-6f);
}

TEST(Camera, PrimaryRaysAreRowMajorPixelCentres) {
    const PinholeCamera camera({{0, 0, 0}, {0, 0, -1}, 90.0f}, 1.0f);
    const std::vector<Ray> rays = camera.primary_rays(4, 3);
    ASSERT_EQ(rays.size(), 12u);
    for (std::size_t y = 0; y < 3; ++y) {
        for (std::size_t x = 0; x < 4; ++x) {
            const Ray expected = camera.pixel_ray(x, y, 4, 3);
            EXPECT_EQ(rays[y * 4 + x].direction, expected.direction);
        }
    }
    EXPECT_LT(rays[0].direction.x, 0.0f); // top left looks left and up
    EXPECT_GT(rays[0].direction.y, 0.0f);
    EXPECT_GT(rays[11].direction.x, 0.0f);
    EXPECT_LT(rays[11].direction.y, 0.0f);
}

TEST(Camera, DegenerateViewsAreErrors) {
    EXPECT_THROW(PinholeCamera({{1, 1, 1}, {1, 1, 1}, 60}, 1), Error);
    EXPECT_THROW(PinholeCamera({{0, 0, 0}, {0, 5, 0}, 60}, 1), Error); // looking along up
    EXPECT_THROW(PinholeCamera({{0, 0, 0}, {0, 0, 1}, 180}, 1), Error);
    EXPECT_THROW(PinholeCamera({{0, 0, 0}, {0, 0, 1}, 60}, 0), Error);
}

TEST(Camera, ParseViewRoundTripsAndRejectsJunk) {
    const View v = parse_view("1.5,-2,3e2,0,0,0,45");
    EXPECT_EQ(v.eye, (Point3{1.5f, -2, 300}));
    EXPECT_EQ(v.look_at, (Point3{0, 0, 0}));
    EXPECT_EQ(v.vfov_deg, 45.0f);
    const View back = parse_view(to_argument(v));
    EXPECT_EQ(back.eye, v.eye);
    EXPECT_EQ(back.vfov_deg, v.vfov_deg);
    for (const char* bad : {"", "1,2,3", "1,2,3,4,5,6", "1,2,3,4,5,6,7,8", "a,2,3,4,5,6,7",
                            "1,2,3,1,2,3,60", "1,2,3,4,5,6,nan", "1,,3,4,5,6,7"})
        EXPECT_THROW(parse_view(bad), Error) << bad;
}

TEST(Camera, TableCoversTheSharedScenesAndFallsBackToFraming) {
    for (const char* stem : {"bunny", "sponza-dabrovic", "sibenik", "conference", "dragon",
                             "dragon_res2", "dragon_res3", "teapot", "cornell_box", "default"}) {
        const auto v = table_view(stem);
        ASSERT_TRUE(v.has_value()) << stem;
        EXPECT_NO_THROW(PinholeCamera(*v, 1.0f)) << stem;
    }
    EXPECT_FALSE(table_view("my_mesh").has_value());
    // An unknown scene's box, a flat one like a scan of a relief, is framed: every corner
    // inside the square image, and the box fills it (some corner near its edge).
    for (const Box3& box : {Box3{{-1, -1, -1}, {1, 1, 1}}, Box3{{10, 0, -3}, {30, 2, 5}}}) {
        const View framed = view_for("my_mesh", box);
        EXPECT_EQ(framed.look_at, box.center());
        EXPECT_FALSE(box.contains(framed.eye));
        const PinholeCamera camera(framed, 1.0f);
        const Vec3 right = normalize(cross(camera.forward(), framed.up));
        const Vec3 up = cross(right, camera.forward());
        const float half = std::tan(0.5f * framed.vfov_deg * kDegree);
        float widest = 0.0f;
        for (int corner = 0; corner < 8; ++corner) {
            const Point3 c{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                           corner & 4 ? box.hi.z : box.lo.z};
            const Vec3 d = c - framed.eye;
            const float depth = dot(d, camera.forward());
            ASSERT_GT(depth, 0.0f);
            const float sx = dot(d, right) / (depth * half), sy = dot(d, up) / (depth * half);
            EXPECT_LE(std::abs(sx), 0.9001f) << corner;
            EXPECT_LE(std::abs(sy), 0.9001f) << corner;
            widest = std::max({widest, std::abs(sx), std::abs(sy)});
        }
        EXPECT_GT(widest, 0.89f);
    }
}

/// Hits of the grid (y = 0) for rays coming down from above, computed analytically.
struct GridHits {
    Mesh grid = make_grid(8);
    std::vector<Ray> primary;
    std::vector<Hit> hits;
    GridHits() {
        const MeshView v = grid.view();
        Rng rng(11);
        for (int i = 0; i < 200; ++i) {
            const Ray r = Ray::half_line(
                {rng.uniform(0.5f, 7.5f), 4, rng.uniform(0.5f, 7.5f)},
                normalize(Vec3{rng.uniform(-0.1f, 0.1f), -1, rng.uniform(-0.1f, 0.1f)}));
            primary.push_back(r);
            if (i % 10 == 9) { // a few misses
                hits.push_back(Hit{});
                continue;
            }
            const float t = -r.origin.y / r.direction.y;
            const Point3 p = r.at(t);
            // Find the triangle and barycentrics of p in the grid.
            for (std::uint32_t prim = 0; prim < v.triangle_count(); ++prim) {
                const Point3 a = v.corner(prim, 0), b = v.corner(prim, 1), c = v.corner(prim, 2);
                const Vec3 e1 = b - a, e2 = c - a, d = p - a;
                const float det = e1.x * e2.z - e1.z * e2.x;
                const float u = (d.x * e2.z - d.z * e2.x) / det;
                const float w = (e1.x * d.z - e1.z * d.x) / det;
                if (u >= 0 && w >= 0 && u + w <= 1) {
                    hits.push_back({t, u, w, prim});
                    break;
                }
            }
        }
    }
};

TEST(Workloads, ShadowRaysGoFromOffsetHitPointsToTheLight) {
    const GridHits g;
    const Point3 light{4, 10, 4};
    const SecondaryRays s = shadow_rays(g.grid.view(), g.primary, g.hits, light, 1e-3f);
    ASSERT_EQ(s.rays.size(), 180u); // one per hit, none for the 20 misses
    for (std::size_t i = 0; i < s.rays.size(); ++i) {
        const Ray& r = s.rays[i];
        const std::uint32_t p = s.primary[i];
        ASSERT_TRUE(g.hits[p].valid());
        EXPECT_NEAR(r.origin.y, 1e-3f, 1e-6f); // lifted off the grid towards the camera side
        const Point3 end = r.at(r.tmax);
        EXPECT_NEAR(length(end - light), 0.0f, 1e-5f);
        EXPECT_EQ(r.tmin, 0.0f);
        EXPECT_EQ(r.tmax, 1.0f);
    }
}

TEST(Workloads, AoAndDiffuseRaysAreCosineDistributedAboutTheFacingNormal) {
    const GridHits g;
    const SecondaryRays ao = ao_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 0.5f, 3);
    ASSERT_EQ(ao.rays.size(), 8u * 180u);
    double mean_cos = 0;
    for (const Ray& r : ao.rays) {
        EXPECT_NEAR(length(r.direction), 1.0f, 1e-5f);
        ASSERT_GT(r.direction.y, 0.0f); // the upper hemisphere: the side the primary came from
        EXPECT_EQ(r.tmax, 0.5f);
        mean_cos += r.direction.y;
    }
    // E[cos theta] = 2/3 for a cosine distribution (1/2 for uniform): 1440 samples, sd ~0.006.
    EXPECT_NEAR(mean_cos / static_cast<double>(ao.rays.size()), 2.0 / 3.0, 0.03);

    const SecondaryRays diffuse = diffuse_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 3);
    ASSERT_EQ(diffuse.rays.size(), 180u);
    for (const Ray& r : diffuse.rays) {
        EXPECT_GT(r.direction.y, 0.0f);
        EXPECT_EQ(r.tmax, kInfinity);
    }
    // Seeded and per primary ray: same seed same rays, other seed other rays.
    EXPECT_EQ(ao_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 0.5f, 3).rays[77].direction,
              ao.rays[77].direction);
    EXPECT_NE(ao_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 0.5f, 4).rays[77].direction,
              ao.rays[77].direction);
}

TEST(Workloads, NormalsFlipTowardsTheIncomingRay) {
    GridHits g;
    for (Ray& r : g.primary) { // the same hits seen from below
        r.origin.y = -r.origin.y;
        r.direction.y = -r.direction.y;
    }
    const SecondaryRays s = diffuse_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 1);
    for (const Ray& r : s.rays) {
        EXPECT_LT(r.origin.y, 0.0f);
        EXPECT_LT(r.direction.y, 0.0f);
    }
}

TEST(Workloads, ScaleHelpersAndBadInput) {
    const Box3 b{{0, 0, 0}, {3, 4, 0}}; // diagonal 5
    EXPECT_FLOAT_EQ(offset_epsilon(b), 5e-4f);
    EXPECT_FLOAT_EQ(ao_distance(b), 0.25f);
    EXPECT_EQ(default_light(b), (Point3{1.5f, 3.8f, 0}));
    const GridHits g;
    std::vector<Hit> short_hits(3);
    EXPECT_THROW(shadow_rays(g.grid.view(), g.primary, short_hits, {}, 1e-3f), Error);
    std::vector<Hit> bad = g.hits;
    bad[0].prim = 100000;
    EXPECT_THROW(ao_rays(g.grid.view(), g.primary, bad, 1e-3f, 1, 1), Error);
}

TEST(Workloads, SceneGeometriesTakeEachHitsTriangleFromTheGeometryItNames) {
    const GridHits g;
    // Geometry 0 is one triangle far away: the grid's hits must be read from geometry 1.
    const std::vector<float> far_positions = {0, 50, 0, 1, 50, 0, 0, 50, 1};
    const std::vector<std::uint32_t> far_indices = {0, 1, 2};
    const std::vector<SceneGeometry> geometries = {{MeshView{far_positions, far_indices}},
                                                   {g.grid.view()}};
    std::vector<Hit> on_grid = g.hits;
    for (Hit& h : on_grid)
        h.geom = 1;
    const SecondaryRays one = ao_rays(g.grid.view(), g.primary, g.hits, 1e-3f, 0.5f, 3);
    const SecondaryRays two = ao_rays(geometries, g.primary, on_grid, 1e-3f, 0.5f, 3);
    ASSERT_EQ(two.rays.size(), one.rays.size());
    for (std::size_t i = 0; i < one.rays.size(); ++i) {
        EXPECT_EQ(two.rays[i].origin, one.rays[i].origin);
        EXPECT_EQ(two.rays[i].direction, one.rays[i].direction);
    }
    const Point3 light{4, 10, 4};
    EXPECT_EQ(shadow_rays(geometries, g.primary, on_grid, light, 1e-3f).rays.size(), 180u);
    // A grid triangle named as geometry 0's, or a geometry that is not there, is an error.
    std::vector<Hit> wrong = on_grid;
    const auto past_one = std::find_if(wrong.begin(), wrong.end(),
                                       [](const Hit& h) { return h.valid() && h.prim > 0; });
    ASSERT_NE(past_one, wrong.end());
    past_one->geom = 0;
    EXPECT_THROW(shadow_rays(geometries, g.primary, wrong, light, 1e-3f), Error);
    past_one->geom = 2;
    EXPECT_THROW(diffuse_rays(geometries, g.primary, wrong, 1e-3f, 3), Error);
}

TEST(Workloads, CosineDirectionIsUnitAndInTheHemisphereForAnyNormal) {
    Rng rng(9);
    for (int i = 0; i < 10000; ++i) {
        Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        if (i % 100 == 0) n = {0, 0, i % 200 == 0 ? -1.0f : 1.0f}; // the basis' special case
        if (length_squared(n) < 1e-6f) continue;
        n = normalize(n);
        const Vec3 d = cosine_direction(n, rng.uniform(), rng.uniform());
        ASSERT_NEAR(length(d), 1.0f, 1e-4f) << i;
        ASSERT_GE(dot(d, n), -1e-6f) << i;
    }
}

} // namespace
} // namespace kdpack::tools
