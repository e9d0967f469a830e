#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "kdpack/plane.hpp"

using namespace kdpack;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kEps = std::numeric_limits<float>::epsilon();

const Plane kZ3 = plane_from_coefficients(0, 0, 1, -3); // z = 3

} // namespace

TEST(Plane, Construction) {
    const Plane p = plane_from_point_normal(Point3{1, 2, 3}, Vec3{0, 0, 2});
    EXPECT_EQ(p.normal, (Vec3{0, 0, 2}));
    EXPECT_EQ(p.d, -6.0f);
    const Plane q = plane_from_coefficients(1, 2, 3, 4);
    EXPECT_EQ(q.normal, (Vec3{1, 2, 3}));
    EXPECT_EQ(q.d, 4.0f);
}

TEST(Plane, SignedDistanceIsInUnitsOfTheNormal) {
    const Plane p = plane_from_point_normal(Point3{1, 2, 3}, Vec3{0, 0, 2});
    EXPECT_EQ(signed_distance(p, Point3{5, -7, 3}), 0.0f);
    EXPECT_EQ(signed_distance(p, Point3{0, 0, 4}), 2.0f);     // 1 unit above, |n| = 2
    EXPECT_EQ(signed_distance(p, Point3{0, 0, 1.5f}), -3.0f); // 1.5 below
}

TEST(Plane, KnownHitsAndDirectionScaling) {
    PlaneHit h = intersect(kZ3, Ray::half_line(Point3{1, 1, 0}, Vec3{0, 0, 1}));
    EXPECT_EQ(h.kind, PlaneHitKind::hit);
    EXPECT_EQ(h.t, 3.0f);
    h = intersect(kZ3, Ray::half_line(Point3{1, 1, 0}, Vec3{0, 0, 2})); // t in units of |D|
    EXPECT_EQ(h.kind, PlaneHitKind::hit);
    EXPECT_EQ(h.t, 1.5f);
    h = intersect(kZ3, Ray::half_line(Point3{0, 0, 0}, Vec3{4, 0, 1})); // oblique
    EXPECT_EQ(h.kind, PlaneHitKind::hit);
    EXPECT_EQ(h.t, 3.0f);
    h = intersect(kZ3, Ray::half_line(Point3{0, 0, 5}, Vec3{0, 0, -1})); // from the back side
    EXPECT_EQ(h.kind, PlaneHitKind::hit);
    EXPECT_EQ(h.t, 2.0f);
}

TEST(Plane, RangeLimitsForRaySegmentAndLine) {
    const Point3 o{0, 0, 0};
    // Plane behind the origin: a ray misses, a line hits at negative t.
    EXPECT_EQ(intersect(kZ3, Ray::half_line(o, Vec3{0, 0, -1})).kind, PlaneHitKind::out_of_range);
    const PlaneHit line = intersect(kZ3, Ray::line(o, Vec3{0, 0, -1}));
    EXPECT_EQ(line.kind, PlaneHitKind::hit);
    EXPECT_EQ(line.t, -3.0f);
    // Segments: too short, ending exactly on the plane (inclusive), crossing it.
    EXPECT_EQ(intersect(kZ3, Ray::segment(o, Point3{0, 0, 2.999f})).kind,
              PlaneHitKind::out_of_range);
    const PlaneHit end = intersect(kZ3, Ray::segment(o, Point3{0, 0, 3}));
    EXPECT_EQ(end.kind, PlaneHitKind::hit);
    EXPECT_EQ(end.t, 1.0f);
    EXPECT_EQ(intersect(kZ3, Ray::segment(o, Point3{0, 0, 6})).t, 0.5f);
    // A ray starting on the plane hits at t = 0 (tmin inclusive), not once tmin > 0.
    const Ray on{Point3{2, 2, 3}, Vec3{0, 1, 1}, 0.0f, kInfinity};
    EXPECT_EQ(intersect(kZ3, on).kind, PlaneHitKind::hit);
    EXPECT_EQ(intersect(kZ3, on).t, 0.0f);
    EXPECT_EQ(intersect(kZ3, Ray{on.origin, on.direction, 1e-4f, kInfinity}).kind,
              PlaneHitKind::out_of_range);
}

TEST(Plane, ParallelCasesAreClassifiedNotDivided) {
    EXPECT_EQ(intersect(kZ3, Ray::line(Point3{0, 0, 0}, Vec3{1, 2, 0})).kind,
              PlaneHitKind::parallel_outside);
    EXPECT_EQ(intersect(kZ3, Ray::line(Point3{7, -1, 3}, Vec3{1, 2, 0})).kind,
              PlaneHitKind::parallel_in_plane);
    // A zero direction is parallel to every plane.
    EXPECT_EQ(intersect(kZ3, Ray::half_line(Point3{0, 0, 3}, Vec3{0, 0, 0})).kind,
              PlaneHitKind::parallel_in_plane);
    EXPECT_EQ(intersect(kZ3, Ray::half_line(Point3{0, 0, 1}, Vec3{0, 0, 0})).kind,
              PlaneHitKind::parallel_outside);
    // A zero normal is no plane: never "in plane", even with d == 0.
    EXPECT_EQ(intersect(plane_from_coefficients(0, 0, 0, 0), Ray{}).kind,
              PlaneHitKind::parallel_outside);
    // Nearly parallel rays divide; an overflowing t is out of range, never a hit at inf.
    const PlaneHit far = intersect(kZ3, Ray::half_line(Point3{}, Vec3{1, 0, 1e-30f}));
    EXPECT_EQ(far.kind, PlaneHitKind::hit);
    EXPECT_FLOAT_EQ(far.t, 3e30f);
    EXPECT_EQ(intersect(kZ3, Ray::half_line(Point3{}, Vec3{1, 0, 1e-40f})).kind,
              PlaneHitKind::out_of_range);
}

TEST(Plane, NonFiniteInputNeverHits) {
    const Vec3 up{0, 0, 1};
    EXPECT_NE(intersect(kZ3, Ray::half_line(Point3{kNaN, 0, 0}, up)).kind, PlaneHitKind::hit);
    EXPECT_NE(intersect(kZ3, Ray::half_line(Point3{}, Vec3{0, kNaN, 1})).kind, PlaneHitKind::hit);
    EXPECT_NE(intersect(kZ3, Ray::half_line(Point3{}, Vec3{0, 0, kInfinity})).kind,
              PlaneHitKind::hit);
    EXPECT_NE(intersect(kZ3, Ray::half_line(Point3{0, 0, -kInfinity}, up)).kind, PlaneHitKind::hit);
    EXPECT_NE(intersect(plane_from_coefficients(0, 0, 1, kNaN), Ray::line(Point3{}, up)).kind,
              PlaneHitKind::hit);
    EXPECT_NE(intersect(plane_from_coefficients(kNaN, 0, 1, -3), Ray::line(Point3{}, up)).kind,
              PlaneHitKind::hit);
    EXPECT_NE(intersect(kZ3, Ray{Point3{}, up, kNaN, kInfinity}).kind, PlaneHitKind::hit);
}

// Random planes and rays (fixed seed), compared with a double-precision evaluation of the same
// formula. Stated bounds (Euclidean units, eps = FLT_EPSILON):
//  * t: |t - t_ref| <= kBound * eps * (|N||O| + |d| + |t||N||D|) / |D.N|: the rounding of
//    N.O + d (cancellation when O is near the plane) and of D.N (when the ray is nearly
//    parallel), both relative to |D.N|; this is the condition number of t.
//  * the hit point lies on the plane: |dist(O + t D)| <= kBound * eps * (|O| + |t D| + |d|/|N|),
//    from rounding N.O + d and rounding H = O + t D to the scale of |H|.
TEST(Plane, RandomizedHitPointsLieOnThePlane) {
    constexpr double kBound = 4.0; // measured maxima are printed; see docs/numerics.md
    std::mt19937 rng(20261213);
    std::uniform_real_distribution<float> coord(-100.0f, 100.0f), unit(-1.0f, 1.0f);
    int hits = 0;
    double worst_t = 0.0, worst_residual = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 n{unit(rng), unit(rng), unit(rng)};
        const Plane plane = plane_from_point_normal(Point3{coord(rng), coord(rng), coord(rng)}, n);
        const Ray ray{Point3{coord(rng), coord(rng), coord(rng)},
                      Vec3{unit(rng), unit(rng), unit(rng)}, unit(rng) * 200.0f, kInfinity};
        const PlaneHit h = intersect(plane, ray);

        const double dn = double(n.x) * ray.direction.x + double(n.y) * ray.direction.y +
                          double(n.z) * ray.direction.z;
        const double num = -(double(n.x) * ray.origin.x + double(n.y) * ray.origin.y +
                             double(n.z) * ray.origin.z + plane.d);
        ASSERT_NE(dn, 0.0); // random directions are never exactly parallel here
        const double t_ref = num / dn;
        const double nlen = length(n);
        const double t_scale = (nlen * length(to_vec(ray.origin)) + std::fabs(plane.d) +
                                std::fabs(t_ref) * nlen * length(ray.direction)) /
                               std::fabs(dn);
        if (h.kind != PlaneHitKind::hit) {
            ASSERT_EQ(h.kind, PlaneHitKind::out_of_range);
            // A miss really has no root in range (up to the stated rounding of t).
            EXPECT_LT(t_ref, ray.tmin + kBound * kEps * t_scale) << i;
            continue;
        }
        ++hits;
        const double t_err = std::fabs(h.t - t_ref) / (kEps * t_scale);
        worst_t = std::max(worst_t, t_err);
        EXPECT_LE(t_err, kBound) << i;
        const Point3 p = ray.at(h.t);
        const double scale = length(to_vec(ray.origin)) + std::fabs(h.t) * length(ray.direction) +
                             std::fabs(plane.d) / nlen;
        const double residual = std::fabs(signed_distance(plane, p)) / nlen / (kEps * scale);
        worst_residual = std::max(worst_residual, residual);
        EXPECT_LE(residual, kBound) << i;
    }
    EXPECT_GT(hits, 5000); // the sample really exercises hits
    std::printf("plane: %d hits; worst t error %.3f, worst residual %.3f (eps * scale)\n", hits,
                worst_t, worst_residual);
}
