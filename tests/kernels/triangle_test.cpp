#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "kdpack/triangle.hpp"

using namespace kdpack;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kEps = std::numeric_limits<float>::epsilon();

const Triangle kXY{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}; // in z = 0, normal +z

/// Hit at (x, y) on kXY from above, straight down.
std::optional<TriangleHit> shoot_xy(float x, float y) {
    return intersect(kXY, Ray::half_line(Point3{x, y, 1}, Vec3{0, 0, -1}));
}

/// Cyclic permutation of coordinates: (x, y, z) -> (z, x, y) applied `times` times. It is a
/// rotation, so it keeps the winding and moves the dominant normal axis z -> x -> y.
Point3 rotate_axes(Point3 p, int times) {
    for (int i = 0; i < times; ++i)
        p = Point3{p.z, p.x, p.y};
    return p;
}
Vec3 rotate_axes(Vec3 v, int times) {
    return to_vec(rotate_axes(to_point(v), times));
}

// Double-precision Moller-Trumbore ("Fast, minimum storage ray/triangle intersection", 1997),
// an independent algorithm: no plane hit first, no projection.
struct DVec {
    double x, y, z;
};
DVec dvec(Vec3 v) {
    return {v.x, v.y, v.z};
}
DVec sub(Point3 a, Point3 b) {
    return {double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z};
}
DVec dcross(DVec a, DVec b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double ddot(DVec a, DVec b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
double dlen(DVec a) {
    return std::sqrt(ddot(a, a));
}
struct MollerTrumbore {
    double t, u, v; // u weight of b, v weight of c
};
MollerTrumbore moller_trumbore(const Triangle& tri, const Ray& ray) {
    const DVec e1 = sub(tri.b, tri.a), e2 = sub(tri.c, tri.a), d = dvec(ray.direction);
    const DVec p = dcross(d, e2);
    const double inv_det = 1.0 / ddot(e1, p);
    const DVec s = sub(ray.origin, tri.a);
    const DVec q = dcross(s, e1);
    return {ddot(e2, q) * inv_det, ddot(s, p) * inv_det, ddot(d, q) * inv_det};
}

} // namespace

TEST(Triangle, KnownHitAndBarycentricConvention) {
    const auto h = shoot_xy(0.25f, 0.5f);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->t, 1.0f);
    EXPECT_EQ(h->u, 0.25f); // weight of b = (1, 0, 0)
    EXPECT_EQ(h->v, 0.5f);  // weight of c = (0, 1, 0)
    EXPECT_EQ(affine(kXY.a, kXY.b, kXY.c, h->u, h->v), (Point3{0.25f, 0.5f, 0}));
    // Reversed winding flips the normal, not the convention: u stays the weight of b.
    const auto r = intersect(Triangle{kXY.a, kXY.c, kXY.b},
                             Ray::half_line(Point3{0.25f, 0.5f, 1}, Vec3{0, 0, -1}));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->u, 0.5f);
    EXPECT_EQ(r->v, 0.25f);
    // Both sides hit (no culling); a scaled direction rescales t only.
    const auto below = intersect(kXY, Ray::half_line(Point3{0.25f, 0.5f, -2}, Vec3{0, 0, 4}));
    ASSERT_TRUE(below);
    EXPECT_EQ(below->t, 0.5f);
    EXPECT_EQ(below->u, 0.25f);
}

TEST(Triangle, EveryProjectionAxisGivesTheSameAnswer) {
    // A general triangle, rotated so that the dominant normal axis is z, x and y in turn.
    const Triangle base{{0.1f, 0.2f, 0.3f}, {2.1f, 0.4f, 0.5f}, {0.3f, 1.7f, 0.2f}};
    const Point3 target = affine(base.a, base.b, base.c, 0.3f, 0.45f);
    const Ray ray0 = Ray::half_line(target + Vec3{0.3f, -0.2f, 2.0f}, Vec3{-0.3f, 0.2f, -2.0f});
    for (int rot = 0; rot < 3; ++rot) {
        const Triangle tri{rotate_axes(base.a, rot), rotate_axes(base.b, rot),
                           rotate_axes(base.c, rot)};
        ASSERT_EQ(dominant_axis(cross(tri.b - tri.a, tri.c - tri.a)), (2 + rot) % 3);
        const Ray ray =
            Ray::half_line(rotate_axes(ray0.origin, rot), rotate_axes(ray0.direction, rot));
        const auto h = intersect(tri, ray);
        ASSERT_TRUE(h) << rot;
        EXPECT_NEAR(h->t, 1.0f, 1e-6f);
        EXPECT_NEAR(h->u, 0.3f, 1e-6f);
        EXPECT_NEAR(h->v, 0.45f, 1e-6f);
    }
}

TEST(Triangle, MissesOutsideEachEdge) {
    EXPECT_FALSE(shoot_xy(0.6f, 0.6f));  // u + v > 1
    EXPECT_FALSE(shoot_xy(-0.1f, 0.5f)); // u < 0
    EXPECT_FALSE(shoot_xy(0.5f, -0.1f)); // v < 0
    EXPECT_FALSE(shoot_xy(5.0f, 5.0f));
}

TEST(Triangle, EdgesAndVerticesAreInclusive) {
    for (auto [x, y] : {std::pair{0.5f, 0.0f},
                        {0.0f, 0.5f},
                        {0.5f, 0.5f},
                        {0.0f, 0.0f},
                        {1.0f, 0.0f},
                        {0.0f, 1.0f}}) {
        const auto h = shoot_xy(x, y);
        ASSERT_TRUE(h) << x << "," << y;
        EXPECT_EQ(h->u, x);
        EXPECT_EQ(h->v, y);
    }
    // Just outside the hypotenuse: u + v is one ulp above 1 in float. (With only one of the
    // two nudged, the float sum rounds back to exactly 1 and is, correctly, a hit.)
    const float above_half = std::nextafter(0.5f, 1.0f);
    EXPECT_FALSE(shoot_xy(above_half, above_half));
    EXPECT_TRUE(shoot_xy(above_half, 0.5f));
}

TEST(Triangle, ParallelRaysNeverHit) {
    // In the plane, crossing the triangle: D.N == 0, reported as no hit rather than divided.
    EXPECT_FALSE(intersect(kXY, Ray::line(Point3{-1, 0.25f, 0}, Vec3{1, 0, 0})));
    // Parallel above it.
    EXPECT_FALSE(intersect(kXY, Ray::line(Point3{-1, 0.25f, 1}, Vec3{1, 0, 0})));
    // Zero direction (parallel to everything).
    EXPECT_FALSE(intersect(kXY, Ray::half_line(Point3{0.25f, 0.25f, 0}, Vec3{0, 0, 0})));
}

TEST(Triangle, RangeLimitsForRaySegmentAndLine) {
    const Point3 below{0.25f, 0.25f, -1};
    EXPECT_FALSE(intersect(kXY, Ray::half_line(below, Vec3{0, 0, -1}))); // behind
    const auto line = intersect(kXY, Ray::line(below, Vec3{0, 0, -1}));
    ASSERT_TRUE(line);
    EXPECT_EQ(line->t, -1.0f);
    EXPECT_FALSE(intersect(kXY, Ray::segment(below, Point3{0.25f, 0.25f, -0.01f})));
    const auto end = intersect(kXY, Ray::segment(below, Point3{0.25f, 0.25f, 0}));
    ASSERT_TRUE(end); // tmax inclusive
    EXPECT_EQ(end->t, 1.0f);
    EXPECT_EQ(intersect(kXY, Ray::segment(below, Point3{0.25f, 0.25f, 1}))->t, 0.5f);
    // Starting on the triangle: t = 0 is a hit with tmin = 0, not with tmin > 0 (the usual
    // self-intersection offset).
    const Ray on = Ray::half_line(Point3{0.25f, 0.25f, 0}, Vec3{0, 0.3f, 1});
    ASSERT_TRUE(intersect(kXY, on));
    EXPECT_EQ(intersect(kXY, on)->t, 0.0f);
    EXPECT_FALSE(intersect(kXY, Ray{on.origin, on.direction, 1e-4f, kInfinity}));
}

TEST(Triangle, DegenerateTrianglesAndBadRaysNeverHit) {
    const Ray down = Ray::half_line(Point3{0.25f, 0.25f, 1}, Vec3{0, 0, -1});
    const Ray oblique = Ray::half_line(Point3{0.25f, 1, 1}, Vec3{0.1f, -1, -1});
    for (const Ray& ray : {down, oblique}) {
        EXPECT_FALSE(intersect(Triangle{{0, 0, 0}, {1, 1, 0}, {2, 2, 0}}, ray)); // collinear
        EXPECT_FALSE(intersect(Triangle{{0, 0, 0}, {0, 0, 0}, {0, 1, 0}}, ray)); // repeated
        EXPECT_FALSE(intersect(Triangle{{0.25f, 0.25f, 0}, {0.25f, 0.25f, 0}, {0.25f, 0.25f, 0}},
                               ray)); // a point
        EXPECT_FALSE(intersect(Triangle{{0, 0, 0}, {1, 0, 0}, {0, kNaN, 0}}, ray));
        EXPECT_FALSE(intersect(Triangle{{0, 0, 0}, {kInfinity, 0, 0}, {0, 1, 0}}, ray));
        EXPECT_FALSE(
            intersect(Triangle{{0, 0, 0}, {3e20f, 0, 0}, {0, 3e20f, 0}}, ray)); // |n| overflows
    }
    EXPECT_FALSE(intersect(kXY, Ray::half_line(Point3{kNaN, 0.25f, 1}, Vec3{0, 0, -1})));
    EXPECT_FALSE(intersect(kXY, Ray::half_line(Point3{0.25f, 0.25f, 1}, Vec3{0, kNaN, -1})));
    // An infinite direction along the normal would give t = 1 / inf = 0 with finite projected
    // coordinates; it must be rejected, not reported as a hit at the origin.
    EXPECT_FALSE(intersect(kXY, Ray::half_line(Point3{0.25f, 0.25f, 1}, Vec3{0, 0, -kInfinity})));
    EXPECT_FALSE(intersect(kXY, Ray{Point3{0.25f, 0.25f, 1}, Vec3{0, 0, -1}, kNaN, kInfinity}));
    EXPECT_FALSE(intersect(kXY, Ray{Point3{0.25f, 0.25f, 1}, Vec3{0, 0, -1}, 0, kNaN}));
    // A tiny but valid triangle still hits.
    const Triangle tiny{{0, 0, 0}, {1e-5f, 0, 0}, {0, 1e-5f, 0}};
    EXPECT_TRUE(intersect(tiny, Ray::half_line(Point3{2.5e-6f, 2.5e-6f, 1}, Vec3{0, 0, -1})));
}

// 100k random triangles and rays (fixed seed) against double-precision Moller-Trumbore.
// Triangles have vertices in a unit-size cube placed up to 50 units from the origin; rays come
// from up to 4 units away, aimed at barycentric targets, half inside and half in
// [-0.25, 1.25]^2, so that more than half hit.
//
// Error scale of a case (derived from the order of operations in triangle.hpp; eps = FLT_EPS):
//   s_t  = eps ((|A - O| + |t D|) |N| |D| + |h| |b| |c|) / |D.N|    rounding of t: as for a
//          plane, plus the rounding of N = b x c (up to eps |b||c|), which tilts the plane
//          about A and so moves the hit by about |h| times the tilt
//   s_uv = (eps (|h| + |b| + |c| + |A - O| + |t D|) + s_t |D|) (|b| + |c|) / |N_k|
//          rounding of u and v: of the 2-D cross products, of h, and the error of t along D
// Near-edge cases are those whose double barycentric margin min(u, v, 1 - u - v) is within
// kBand * s_uv of zero: there the float classification may legitimately differ. Outside that
// band the hit/miss decision must agree on every case, and t, u, v must be within kBound of
// their scales. The measured worst ratios and the counts are printed (docs/numerics.md).
TEST(Triangle, RandomizedAgainstDoubleMollerTrumbore) {
    constexpr double kBound = 4.0, kBand = 2.0;
    std::mt19937 rng(424242);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), bary(-0.25f, 1.25f), inside(0, 1);
    int hits = 0, agree = 0, near_edge = 0, near_edge_disagree = 0;
    double worst_t = 0.0, worst_uv = 0.0;
    constexpr int kCases = 100000;
    for (int i = 0; i < kCases; ++i) {
        const Vec3 offset = Vec3{unit(rng), unit(rng), unit(rng)} * (50.0f * std::fabs(unit(rng)));
        const Point3 base = to_point(offset);
        const Triangle tri{base + Vec3{unit(rng), unit(rng), unit(rng)},
                           base + Vec3{unit(rng), unit(rng), unit(rng)},
                           base + Vec3{unit(rng), unit(rng), unit(rng)}};
        float wb = bary(rng), wc = bary(rng);
        if (i % 2 == 0) { // half the targets inside the triangle, the rest spread around it
            wb = inside(rng), wc = inside(rng);
            if (wb + wc > 1.0f) wb = 1.0f - wb, wc = 1.0f - wc;
        }
        const Point3 target = affine(tri.a, tri.b, tri.c, wb, wc);
        const Point3 origin = target + Vec3{unit(rng), unit(rng), unit(rng)} * 4.0f;
        const Ray ray = Ray::half_line(origin, (target - origin) * (0.5f + std::fabs(unit(rng))));

        const MollerTrumbore ref = moller_trumbore(tri, ray);
        const auto got = intersect(tri, ray);
        const bool ref_hit = ref.t >= 0.0 && ref.u >= 0.0 && ref.v >= 0.0 && ref.u + ref.v <= 1.0;

        const Vec3 b = tri.b - tri.a, c = tri.c - tri.a, n = cross(b, c);
        const double dn = std::fabs(double(dot(ray.direction, n)));
        const double dlen_d = length(ray.direction), nlen = length(n);
        const DVec h_ref = {ref.u * b.x + ref.v * c.x, ref.u * b.y + ref.v * c.y,
                            ref.u * b.z + ref.v * c.z};
        const double reach = dlen(sub(tri.a, ray.origin)) + std::fabs(ref.t) * dlen_d;
        const double s_t =
            kEps * (reach * nlen * dlen_d + dlen(h_ref) * length(b) * length(c)) / dn;
        const double edges = length(b) + length(c);
        const double s_uv = (kEps * (dlen(h_ref) + edges + reach) + s_t * dlen_d) * edges /
                            std::fabs(n[dominant_axis(n)]);
        const double margin = std::min({ref.u, ref.v, 1.0 - ref.u - ref.v, ref.t});

        if (std::fabs(margin) <= kBand * s_uv || std::fabs(ref.t) <= kBand * s_t) {
            ++near_edge;
            if (got.has_value() != ref_hit) ++near_edge_disagree;
            continue;
        }
        ASSERT_EQ(got.has_value(), ref_hit) << i << " margin " << margin << " s_uv " << s_uv;
        ++agree;
        if (!got) continue;
        ++hits;
        worst_t = std::max(worst_t, std::fabs(got->t - ref.t) / s_t);
        worst_uv = std::max(worst_uv,
                            std::max(std::fabs(got->u - ref.u), std::fabs(got->v - ref.v)) / s_uv);
        EXPECT_LE(std::fabs(got->t - ref.t), kBound * s_t) << i;
        EXPECT_LE(std::fabs(got->u - ref.u), kBound * s_uv) << i;
        EXPECT_LE(std::fabs(got->v - ref.v), kBound * s_uv) << i;
        // The hit point lies on the triangle: the ray point and the barycentric point agree.
        const Point3 on_ray = ray.at(got->t), on_tri = affine(tri.a, tri.b, tri.c, got->u, got->v);
        EXPECT_LE(length(on_ray - on_tri),
                  kBound * (s_uv * edges + s_t * dlen_d) + 4.0 * kEps * length(to_vec(on_ray)))
            << i;
    }
    EXPECT_GT(hits, 50000);
    EXPECT_LT(near_edge, kCases / 200); // the excluded band is under 0.5% of the cases
    std::printf("triangle: %d agree (%d hits), %d near-edge excluded (%d of them disagree); "
                "worst t error %.3f s_t, worst u/v error %.3f s_uv\n",
                agree, hits, near_edge, near_edge_disagree, worst_t, worst_uv);
}
