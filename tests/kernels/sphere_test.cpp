// Ray-sphere: analytic cases, defined misses for bad input, the distant-small-sphere
// cancellation case, and a randomized comparison against an independent double-precision
// geometric solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "kdpack/sphere.hpp"

using namespace kdpack;

namespace {

const Sphere kUnit{{0, 0, 0}, 1.0f};
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The double-precision reference, formulated geometrically (closest approach of the line to
// the centre, then the half chord) rather than as the float kernel's quadratic. Returns the
// full root interval of the line; empty when the line misses.
struct RefRoots {
    double t0, t1;
    double miss_distance; // distance from the centre to the line
    bool real;
};
RefRoots reference_roots(const Sphere& s, const Ray& r) {
    const double fx = double(r.origin.x) - s.center.x, fy = double(r.origin.y) - s.center.y,
                 fz = double(r.origin.z) - s.center.z;
    const double dx = r.direction.x, dy = r.direction.y, dz = r.direction.z;
    const double a = dx * dx + dy * dy + dz * dz;
    const double tc = -(fx * dx + fy * dy + fz * dz) / a; // closest approach
    const double px = fx + tc * dx, py = fy + tc * dy, pz = fz + tc * dz;
    const double l2 = px * px + py * py + pz * pz;
    const double rr = double(s.radius) * s.radius;
    if (l2 > rr) return {0, 0, std::sqrt(l2), false};
    const double half = std::sqrt((rr - l2) / a);
    return {tc - half, tc + half, std::sqrt(l2), true};
}

// Distance, in double, from the float hit point's exact position to the sphere surface.
double surface_distance(const Sphere& s, const Ray& r, float t) {
    const double x = double(r.origin.x) + double(t) * r.direction.x - s.center.x;
    const double y = double(r.origin.y) + double(t) * r.direction.y - s.center.y;
    const double z = double(r.origin.z) + double(t) * r.direction.z - s.center.z;
    return std::fabs(std::sqrt(x * x + y * y + z * z) - s.radius);
}

// Tolerance for |(|p - C| - r)|: a few float roundings of the quantities the kernel works with,
// whose size is |O - C| + r (see docs/numerics.md, "Quadrics").
double surface_tolerance(const Sphere& s, const Ray& r) {
    return 4.0 * FLT_EPSILON * (length(r.origin - s.center) + s.radius);
}

} // namespace

TEST(Sphere, KnownHitAndMiss) {
    const Interval hit = intersect(kUnit, Ray::half_line({0, 0, -5}, {0, 0, 1}));
    ASSERT_FALSE(hit.empty());
    EXPECT_FLOAT_EQ(hit.enter, 4.0f);
    EXPECT_FLOAT_EQ(hit.exit, 6.0f);
    EXPECT_TRUE(intersect(kUnit, Ray::half_line({1.5f, 0, -5}, {0, 0, 1})).empty());
    EXPECT_TRUE(intersect(kUnit, Ray::half_line({0, 0, -5}, {1, 0, 0})).empty());

    // Off-centre chord: x = 0.6 gives z = +-0.8.
    const Interval chord = intersect(kUnit, Ray::half_line({0.6f, 0, -5}, {0, 0, 1}));
    ASSERT_FALSE(chord.empty());
    EXPECT_NEAR(chord.enter, 4.2f, 1e-6f);
    EXPECT_NEAR(chord.exit, 5.8f, 1e-6f);
}

TEST(Sphere, NonUnitDirectionScalesT) {
    const Sphere s{{1, 2, 3}, 2.0f};
    const Interval i = intersect(s, Ray::half_line({1, 2, -7}, {0, 0, 4}));
    ASSERT_FALSE(i.empty());
    EXPECT_FLOAT_EQ(i.enter, 2.0f); // z = 1
    EXPECT_FLOAT_EQ(i.exit, 3.0f);  // z = 5
}

TEST(Sphere, TangentRayIsOnePointInterval) {
    const Interval i = intersect(kUnit, Ray::half_line({1, 0, -5}, {0, 0, 1}));
    ASSERT_FALSE(i.empty());
    EXPECT_FLOAT_EQ(i.enter, 5.0f);
    EXPECT_FLOAT_EQ(i.exit, 5.0f);
    EXPECT_TRUE(intersect(kUnit, Ray::half_line({1.0001f, 0, -5}, {0, 0, 1})).empty());
}

TEST(Sphere, OriginInsideEntersAtTmin) {
    const Interval i = intersect(kUnit, Ray::half_line({0, 0, 0.5f}, {0, 0, 1}));
    ASSERT_FALSE(i.empty());
    EXPECT_EQ(i.enter, 0.0f);
    EXPECT_FLOAT_EQ(i.exit, 0.5f);

    Ray r = Ray::half_line({0, 0, 0.5f}, {0, 0, -1});
    r.tmin = 0.25f;
    const Interval j = intersect(kUnit, r);
    ASSERT_FALSE(j.empty());
    EXPECT_EQ(j.enter, 0.25f);
    EXPECT_FLOAT_EQ(j.exit, 1.5f);
}

TEST(Sphere, OriginOnSurface) {
    // Leaving the surface outward: the only root in range is t = 0 itself.
    const Interval out = intersect(kUnit, Ray::half_line({0, 0, 1}, {0, 0, 1}));
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.enter, 0.0f);
    EXPECT_EQ(out.exit, 0.0f);
    // Going through: [0, 2].
    const Interval in = intersect(kUnit, Ray::half_line({0, 0, 1}, {0, 0, -1}));
    ASSERT_FALSE(in.empty());
    EXPECT_EQ(in.enter, 0.0f);
    EXPECT_FLOAT_EQ(in.exit, 2.0f);
    // Tangent at the origin itself: b = 0 and disc = 0, the q == 0 branch.
    const Interval touch = intersect(kUnit, Ray::half_line({0, 0, 1}, {1, 0, 0}));
    ASSERT_FALSE(touch.empty());
    EXPECT_EQ(touch.enter, 0.0f);
    EXPECT_EQ(touch.exit, 0.0f);
}

TEST(Sphere, RangeLimitsSegmentRayLine) {
    // Sphere behind the origin: missed by the half line, found by the line.
    EXPECT_TRUE(intersect(kUnit, Ray::half_line({0, 0, 5}, {0, 0, 1})).empty());
    const Interval line = intersect(kUnit, Ray::line({0, 0, 5}, {0, 0, 1}));
    ASSERT_FALSE(line.empty());
    EXPECT_FLOAT_EQ(line.enter, -6.0f);
    EXPECT_FLOAT_EQ(line.exit, -4.0f);

    // Segments (t in [0, 1], D = P2 - P1).
    EXPECT_TRUE(intersect(kUnit, Ray::segment({0, 0, -5}, {0, 0, -1.5f})).empty());
    const Interval into = intersect(kUnit, Ray::segment({0, 0, -5}, {0, 0, 0}));
    ASSERT_FALSE(into.empty());
    EXPECT_FLOAT_EQ(into.enter, 0.8f);
    EXPECT_EQ(into.exit, 1.0f); // clipped at the segment's end
    const Interval inside = intersect(kUnit, Ray::segment({0, 0, -0.5f}, {0, 0, 0.5f}));
    ASSERT_FALSE(inside.empty());
    EXPECT_EQ(inside.enter, 0.0f);
    EXPECT_EQ(inside.exit, 1.0f);
    // The range ends exactly at the entry root: still a (one-point) overlap, ranges are closed.
    Ray r = Ray::half_line({0, 0, -5}, {0, 0, 1});
    r.tmax = 4.0f;
    const Interval edge = intersect(kUnit, r);
    ASSERT_FALSE(edge.empty());
    EXPECT_EQ(edge.enter, 4.0f);
    EXPECT_EQ(edge.exit, 4.0f);
}

TEST(Sphere, BadInputIsADefinedMiss) {
    const Ray good = Ray::half_line({0, 0, -5}, {0, 0, 1});
    ASSERT_FALSE(intersect(kUnit, good).empty());
    auto with = [&](auto edit) {
        Ray r = good;
        edit(r);
        return intersect(kUnit, r);
    };
    EXPECT_TRUE(with([](Ray& r) { r.direction = {0, 0, 0}; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.direction = {0, 0, 1e-30f}; }).empty()); // |D|^2 underflows
    EXPECT_TRUE(with([](Ray& r) { r.origin.x = kNaN; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.origin.z = -kInfinity; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.direction.y = kNaN; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.direction.z = kInfinity; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.tmin = kNaN; }).empty());
    EXPECT_TRUE(with([](Ray& r) { r.tmax = kNaN; }).empty());
    EXPECT_TRUE(with([](Ray& r) {
                    r.tmin = 7.0f;
                    r.tmax = 6.5f;
                }).empty());
    EXPECT_TRUE(intersect(Sphere{{0, 0, 0}, 0.0f}, good).empty());
    EXPECT_TRUE(intersect(Sphere{{0, 0, 0}, -1.0f}, good).empty());
    EXPECT_TRUE(intersect(Sphere{{0, 0, 0}, kNaN}, good).empty());
    EXPECT_TRUE(intersect(Sphere{{0, 0, 0}, kInfinity}, good).empty());
    EXPECT_TRUE(intersect(Sphere{{kNaN, 0, 0}, 1.0f}, good).empty());
    // Finite but huge: the squares overflow; the result is a miss, never an inf/NaN interval.
    EXPECT_TRUE(intersect(Sphere{{0, 0, 3e38f}, 1.0f}, good).empty());
    const Interval big = intersect(kUnit, Ray::half_line({0, 0, -3e38f}, {0, 0, 1}));
    EXPECT_TRUE(big.empty() || (std::isfinite(big.enter) && std::isfinite(big.exit)));
}

TEST(Sphere, NormalIsUnitOutward) {
    const Sphere s{{1, -2, 0.5f}, 3.0f};
    const Ray r = Ray::half_line({10, 1, -4}, {-1, -0.3f, 0.4f});
    const Interval i = intersect(s, r);
    ASSERT_FALSE(i.empty());
    for (float t : {i.enter, i.exit}) {
        const Point3 p = r.at(t);
        const Vec3 n = sphere_normal(s, p);
        EXPECT_NEAR(length(n), 1.0f, 1e-6f);
        EXPECT_GT(dot(n, p - s.center), 0.0f);
        EXPECT_NEAR(length(cross(n, p - s.center)), 0.0f, 1e-5f);
    }
    EXPECT_LT(dot(sphere_normal(s, r.at(i.enter)), r.direction), 0.0f); // entry faces the ray
    EXPECT_GT(dot(sphere_normal(s, r.at(i.exit)), r.direction), 0.0f);
}

// Origin just outside the surface, ray going in: the entry root is tiny (c small), and
// -b/2 - sqrt(disc) would cancel (relative error ~ b^2 / (4ac) ulps, ~1e-4 here). t = c / q
// keeps it to a few ulps. The radius is chosen so that r^2 and c are exact in float.
TEST(Sphere, NearRootKeepsRelativePrecision) {
    const Sphere s{{0, 0, 0}, 6.0f - 1.0f / 256.0f}; // |O|^2 = 36, c = 36 - r^2 ~ 0.047
    for (Vec3 d : {Vec3{-1, 0, 0}, Vec3{-1, -1, 0}, Vec3{-2, -1, -1}, Vec3{0, -1, -3}}) {
        const Ray r = Ray::half_line({4, 4, 2}, d);
        const Interval hit = intersect(s, r);
        const RefRoots ref = reference_roots(s, r);
        ASSERT_TRUE(ref.real && ref.t0 > 0);
        ASSERT_FALSE(hit.empty());
        EXPECT_NEAR(hit.enter, ref.t0, 4.0 * FLT_EPSILON * ref.t0);
        EXPECT_NEAR(hit.exit, ref.t1, 4.0 * FLT_EPSILON * ref.t1);
    }
}

// The textbook b^2 - 4ac discriminant, in float, for contrast in the cancellation test.
bool naive_hits(const Sphere& s, const Ray& r) {
    const Vec3 f = r.origin - s.center;
    const float a = dot(r.direction, r.direction);
    const float b = 2.0f * dot(f, r.direction);
    const float c = dot(f, f) - s.radius * s.radius;
    const float disc = b * b - 4.0f * a * c;
    if (disc < 0.0f) return false;
    const float t = (-b - std::sqrt(disc)) / (2.0f * a);
    return t >= r.tmin && t <= r.tmax;
}

// A small sphere 1e4 units away: b^2 and 4ac are ~4e8 and their float rounding (~32) swamps
// the true discriminant (~4 r^2 |D|^2). Every ray aimed inside 0.9 r must still hit, with the
// hit point on the surface.
TEST(Sphere, DistantSmallSphereKeepsItsHits) {
    std::mt19937 rng(20261213);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int naive_losses = 0;
    double worst = 0; // distance / tolerance
    constexpr int kRays = 2000;
    for (int i = 0; i < kRays; ++i) {
        Vec3 axis{u(rng), u(rng), u(rng)};
        if (length_squared(axis) < 0.01f) axis = {1, 0, 0};
        axis = normalize(axis);
        const Sphere s{to_point(1e4f * axis), 0.5f};
        // Aim at a point of the disc through the centre facing the origin, within 0.9 r.
        Vec3 side =
            normalize(cross(axis, std::fabs(axis.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
        const Vec3 up = cross(axis, side);
        const float rho = 0.9f * s.radius * std::sqrt(0.5f * (u(rng) + 1.0f));
        const float phi = 3.14159265f * u(rng);
        const Point3 target = s.center + rho * (std::cos(phi) * side + std::sin(phi) * up);
        const Ray r = Ray::half_line({0, 0, 0}, target - Point3{0, 0, 0});
        // The aimed-at point is inside by at least 0.1 r, far more than the float rounding of
        // the direction (~1e4 * 1e-7), so the exact answer is a hit.
        ASSERT_TRUE(reference_roots(s, r).real);
        const Interval hit = intersect(s, r);
        ASSERT_FALSE(hit.empty()) << "ray " << i;
        EXPECT_LE(surface_distance(s, r, hit.enter), surface_tolerance(s, r)) << "ray " << i;
        EXPECT_LE(surface_distance(s, r, hit.exit), surface_tolerance(s, r)) << "ray " << i;
        worst = std::max({worst, surface_distance(s, r, hit.enter) / surface_tolerance(s, r),
                          surface_distance(s, r, hit.exit) / surface_tolerance(s, r)});
        if (!naive_hits(s, r)) ++naive_losses;
    }
    std::printf("sphere 1e4 away: textbook formula lost %d of %d hits, kernel 0; worst surface "
                "distance %.3f of the bound\n",
                naive_losses, kRays, worst);
    // Shows the case is a real one: the textbook formula loses many of these hits.
    EXPECT_GT(naive_losses, kRays / 10);
}

// Random spheres and rays (unnormalised directions, all three ranges): every float hit lies on
// the surface and inside the range, and every float miss is a true miss of the double solve
// (up to a margin around tangency and the range ends, where either answer is correct).
TEST(Sphere, RandomAgainstDoubleReference) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0, misses = 0;
    double worst = 0; // surface distance / tolerance
    for (int i = 0; i < 20000; ++i) {
        const Sphere s{{10 * u(rng), 10 * u(rng), 10 * u(rng)}, 0.1f + 2.5f * (u(rng) + 1.0f)};
        Ray r;
        r.origin = {20 * u(rng), 20 * u(rng), 20 * u(rng)};
        // Aim roughly at the sphere half of the time so that hits are common.
        const Vec3 aim = i % 2 ? s.center - r.origin : Vec3{u(rng), u(rng), u(rng)};
        const Vec3 jitter{u(rng), u(rng), u(rng)};
        r.direction = (aim + 3.0f * jitter) * (0.1f + 5.0f * (u(rng) + 1.0f));
        if (length_squared(r.direction) < 1e-6f) continue;
        switch (i % 3) {
        case 0:
            break; // half line
        case 1:
            r.tmin = -kInfinity;
            break;
        case 2:
            r.tmin = 2.0f * u(rng);
            r.tmax = r.tmin + 2.0f * (u(rng) + 1.0f);
            break;
        }
        const Interval got = intersect(s, r);
        const RefRoots ref = reference_roots(s, r);
        const double scale = length(r.origin - s.center) + s.radius;
        const double tol = surface_tolerance(s, r);
        if (!got.empty()) {
            ++hits;
            ASSERT_TRUE(r.contains(got.enter) && r.contains(got.exit)) << i;
            ASSERT_LE(got.enter, got.exit);
            // Endpoints are roots unless clipped to the range; clipped ends lie inside.
            for (float t : {got.enter, got.exit}) {
                if (t == r.tmin || t == r.tmax) {
                    const double slack = 1e-5 * scale / length(r.direction);
                    EXPECT_TRUE(ref.real && t >= ref.t0 - slack && t <= ref.t1 + slack) << i;
                } else {
                    EXPECT_LE(surface_distance(s, r, t), tol) << i;
                    worst = std::max(worst, surface_distance(s, r, t) / tol);
                }
            }
        } else {
            ++misses;
            // A miss: either the line misses by more than the margin, or the root interval
            // ends outside the range by more than the margin.
            const double margin = 1e-5 * scale;
            if (ref.real && ref.miss_distance < s.radius - margin) {
                const double slack = margin / length(r.direction);
                EXPECT_TRUE(ref.t1 < r.tmin + slack || ref.t0 > r.tmax - slack)
                    << "lost hit " << i << " roots " << ref.t0 << " " << ref.t1;
            }
        }
    }
    std::printf("sphere random: %d hits, %d misses; worst surface distance %.3f of the bound\n",
                hits, misses, worst);
    // The mix really exercises both outcomes.
    EXPECT_GT(hits, 3000);
    EXPECT_GT(misses, 3000);
}
