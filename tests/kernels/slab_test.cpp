#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "kdpack/slab.hpp"

using namespace kdpack;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kEps = std::numeric_limits<float>::epsilon();

const Box3 kUnit{{0, 0, 0}, {1, 1, 1}};

void expect_interval(Interval got, float enter, float exit) {
    EXPECT_FALSE(got.empty());
    EXPECT_EQ(got.enter, enter);
    EXPECT_EQ(got.exit, exit);
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Double-precision reference box interval by an independent formulation: per axis with a
// non-zero direction, clip by the two plane parameters; with a zero direction the origin must
// lie inside the slab (inclusive). Returns empty as enter > exit.
struct RefInterval {
    double enter, exit;
    bool empty() const { return !(enter <= exit); }
};
RefInterval reference(const Box3& box, const Ray& ray) {
    double enter = ray.tmin, exit = ray.tmax;
    for (int a = 0; a < 3; ++a) {
        const double o = ray.origin[a], d = ray.direction[a];
        if (d == 0.0) {
            if (o < box.lo[a] || o > box.hi[a]) return {1.0, 0.0};
            continue;
        }
        const double t1 = (box.lo[a] - o) / d, t2 = (box.hi[a] - o) / d;
        enter = std::max(enter, std::min(t1, t2));
        exit = std::min(exit, std::max(t1, t2));
    }
    return {enter, exit};
}

} // namespace

TEST(Slab, TwoParallelPlanes) {
    const Vec3 z{0, 0, 1};
    // Planes z = 1 and z = 3; the labels near/far do not need to match the ray's order.
    expect_interval(intersect_slab(Ray::half_line(Point3{}, z), z, -1, -3), 1, 3);
    expect_interval(intersect_slab(Ray::half_line(Point3{}, z), z, -3, -1), 1, 3);
    expect_interval(intersect_slab(Ray::half_line(Point3{0, 0, 4}, -z), z, -1, -3), 1, 3);
    // Non-unit normal: same planes, 2z - 2 = 0 and 2z - 6 = 0; t stays in units of |D|.
    expect_interval(intersect_slab(Ray::half_line(Point3{}, 2.0f * z), 2.0f * z, -2, -6), 0.5f,
                    1.5f);
    // Oblique normal: planes x + y = 2 and x + y = 4 along D = (1, 1, 0).
    expect_interval(intersect_slab(Ray::half_line(Point3{}, Vec3{1, 1, 0}), Vec3{1, 1, 0}, -2, -4),
                    1, 2);
    // Behind: a ray misses, a line gets negative parameters.
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, -z), z, -1, -3).empty());
    expect_interval(intersect_slab(Ray::line(Point3{}, -z), z, -1, -3), -3, -1);
    // Starting inside: clipped by tmin.
    expect_interval(intersect_slab(Ray::half_line(Point3{0, 0, 2}, z), z, -1, -3), 0, 1);
    // Segment ending before, exactly at (inclusive), and beyond the first plane.
    EXPECT_TRUE(intersect_slab(Ray::segment(Point3{}, Point3{0, 0, 0.5f}), z, -1, -3).empty());
    expect_interval(intersect_slab(Ray::segment(Point3{}, Point3{0, 0, 1}), z, -1, -3), 1, 1);
    expect_interval(intersect_slab(Ray::segment(Point3{}, Point3{0, 0, 2}), z, -1, -3), 0.5f, 1);
}

TEST(Slab, ParallelRays) {
    const Vec3 z{0, 0, 1}, x{1, 0, 0};
    // Inside: the slab imposes nothing, the window is returned unchanged.
    expect_interval(intersect_slab(Ray::half_line(Point3{0, 0, 2}, x), z, -1, -3), 0, kInfinity);
    expect_interval(intersect_slab(Ray::line(Point3{0, 0, 2}, x), z, -1, -3), -kInfinity,
                    kInfinity);
    // Outside on either side, for both signs of the zero component: empty.
    for (float zero : {0.0f, -0.0f}) {
        const Vec3 d{1, 0, zero};
        EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{0, 0, 0}, d), z, -1, -3).empty());
        EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{0, 0, 4}, d), z, -1, -3).empty());
        EXPECT_TRUE(intersect_slab(Ray::line(Point3{0, 0, 4}, d), z, -1, -3).empty());
        // Exactly on a boundary plane (0 * inf = NaN): inclusive, no constraint.
        expect_interval(intersect_slab(Ray::half_line(Point3{0, 0, 1}, d), z, -1, -3), 0,
                        kInfinity);
        expect_interval(intersect_slab(Ray::half_line(Point3{0, 0, 3}, d), z, -1, -3), 0,
                        kInfinity);
        // A zero-thickness slab containing the ray.
        expect_interval(intersect_slab(Ray::segment(Point3{0, 0, 1}, Point3{5, 0, 1}), z, -1, -1),
                        0, 1);
    }
}

TEST(Slab, InvalidInputIsEmpty) {
    const Vec3 z{0, 0, 1};
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, z), Vec3{}, -1, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, z), Vec3{0, kNaN, 1}, -1, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, z), z, kNaN, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, z), z, -1, -kInfinity).empty());
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{kNaN, 0, 0}, z), z, -1, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray::half_line(Point3{}, Vec3{0, 0, kInfinity}), z, -1, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray{Point3{}, z, kNaN, kInfinity}, z, -1, -3).empty());
    EXPECT_TRUE(intersect_slab(Ray{Point3{}, z, 0, kNaN}, z, -1, -3).empty());
}

TEST(Box, KnownHitsMissesAndInside) {
    const Vec3 x{1, 0, 0};
    expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, 0.5f, 0.5f}, x)), 1, 2);
    expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, 0.5f, 0.5f}, 2.0f * x)), 0.5f, 1);
    expect_interval(intersect(kUnit, Ray::half_line(Point3{0.5f, 0.5f, 0.5f}, x)), 0, 0.5f);
    expect_interval(intersect(kUnit, Ray::line(Point3{0.5f, 0.5f, 0.5f}, x)), -0.5f, 0.5f);
    expect_interval(intersect(kUnit, Ray::line(Point3{2, 0.5f, 0.5f}, x)), -2, -1);
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(Point3{2, 0.5f, 0.5f}, x)).empty());
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(Point3{-1, 2, 0.5f}, x)).empty());
    // Diagonal through two corners.
    expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, -1, -1}, Vec3{1, 1, 1})), 1, 2);
    // A diagonal missing the box: the x and y slabs overlap in t only outside the z slab.
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(Point3{-1, -1, 3}, Vec3{1, 1, 0.5f})).empty());
}

TEST(Box, RangeLimits) {
    const Point3 o{-1, 0.5f, 0.5f};
    EXPECT_TRUE(intersect(kUnit, Ray::segment(o, Point3{-0.5f, 0.5f, 0.5f})).empty());
    expect_interval(intersect(kUnit, Ray::segment(o, Point3{0, 0.5f, 0.5f})), 1, 1); // touches
    expect_interval(intersect(kUnit, Ray::segment(o, Point3{3, 0.5f, 0.5f})), 0.25f, 0.5f);
    expect_interval(intersect(kUnit, Ray{o, Vec3{1, 0, 0}, 1.5f, 1.75f}), 1.5f, 1.75f);
    EXPECT_TRUE(intersect(kUnit, Ray{o, Vec3{1, 0, 0}, 2.5f, 3.0f}).empty());
    // Origin on a face, pointing out: the single boundary point t = 0 (inclusive).
    expect_interval(intersect(kUnit, Ray::half_line(Point3{1, 0.5f, 0.5f}, Vec3{1, 0, 0})), 0, 0);
}

TEST(Box, ZeroDirectionComponentsAndFaces) {
    for (float zero : {0.0f, -0.0f}) {
        const Vec3 d{1, zero, zero};
        // Grazing along an edge or a face, both signs of zero: inclusive, hits.
        expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, 0, 0}, d)), 1, 2);
        expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, 1, 1}, d)), 1, 2);
        expect_interval(intersect(kUnit, Ray::half_line(Point3{-1, 0.5f, 1}, d)), 1, 2);
        // One ulp outside a face: misses.
        EXPECT_TRUE(
            intersect(kUnit, Ray::half_line(Point3{-1, std::nextafter(1.0f, 2.0f), 0.5f}, d))
                .empty());
        EXPECT_TRUE(
            intersect(kUnit, Ray::half_line(Point3{-1, std::nextafter(0.0f, -1.0f), 0.5f}, d))
                .empty());
        // Zero direction: a point, inside for every t or never.
        const Vec3 none{zero, zero, zero};
        expect_interval(intersect(kUnit, Ray::half_line(Point3{0.5f, 0.5f, 0.5f}, none)), 0,
                        kInfinity);
        expect_interval(intersect(kUnit, Ray::line(Point3{1, 0, 0.5f}, none)), -kInfinity,
                        kInfinity);
        for (Point3 outside :
             {Point3{-1, 0.5f, 0.5f}, Point3{2, 0.5f, 0.5f}, Point3{0.5f, 3, -2}}) {
            EXPECT_TRUE(intersect(kUnit, Ray::half_line(outside, none)).empty());
            EXPECT_TRUE(intersect(kUnit, Ray::line(outside, none)).empty());
        }
    }
}

TEST(Box, FlatAndEmptyBoxes) {
    const Box3 flat{{0, 0, 1}, {1, 1, 1}}; // zero thickness in z
    expect_interval(intersect(flat, Ray::half_line(Point3{0.5f, 0.5f, 0}, Vec3{0, 0, 1})), 1, 1);
    expect_interval(intersect(flat, Ray::half_line(Point3{-1, 0.5f, 1}, Vec3{1, 0, 0})), 1, 2);
    EXPECT_TRUE(intersect(Box3{}, Ray::line(Point3{}, Vec3{1, 1, 1})).empty());
    EXPECT_TRUE(intersect(Box3{}, Ray::line(Point3{}, Vec3{0, 0, 0})).empty());
    const Box3 inverted{{0, 0, 0}, {1, -1, 1}};
    EXPECT_TRUE(intersect(inverted, Ray::line(Point3{0.5f, 0, 0.5f}, Vec3{1, 0, 0})).empty());
    const Box3 nan_box{{0, 0, 0}, {1, kNaN, 1}};
    EXPECT_TRUE(intersect(nan_box, Ray::line(Point3{0.5f, 0.5f, 0.5f}, Vec3{1, 0, 0})).empty());
    const Box3 all{{-kInfinity, -kInfinity, -kInfinity}, {kInfinity, kInfinity, kInfinity}};
    expect_interval(intersect(all, Ray::half_line(Point3{}, Vec3{1, 0, 0})), 0, kInfinity);
}

TEST(Box, NonFiniteRaysAreEmpty) {
    const Point3 o{-1, 0.5f, 0.5f};
    const Vec3 x{1, 0, 0};
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(Point3{kNaN, 0.5f, 0.5f}, x)).empty());
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(Point3{-kInfinity, 0.5f, 0.5f}, x)).empty());
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(o, Vec3{1, kNaN, 0})).empty());
    EXPECT_TRUE(intersect(kUnit, Ray::half_line(o, Vec3{kInfinity, 0, 0})).empty());
    EXPECT_TRUE(intersect(kUnit, Ray{o, x, kNaN, kInfinity}).empty());
    EXPECT_TRUE(intersect(kUnit, Ray{o, x, 0, kNaN}).empty());
}

// Random boxes and rays (fixed seed), half aimed at the box, a fifth of the direction components
// exactly +-0 and some origins exactly on a face plane, to exercise the IEEE paths. Checks:
//  * the precomputed-inverse form is bit-identical to the plain form;
//  * the box interval equals the intersection of three intersect_slab calls (same values);
//  * against the double reference: entry/exit agree within kBound eps |t| (the float path
//    rounds lo - O, 1/D and the product: three roundings of eps/2 each);
//  * hit/miss agrees, except when the reference interval is shorter than the rounding of its
//    ends (grazing an edge or corner); those are counted and must be rare;
//  * the entry and exit points lie in the box padded by the same rounding.
TEST(Box, RandomizedAgainstDoubleReference) {
    constexpr double kBound = 2.0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coord(-4.0f, 4.0f), unit(-1.0f, 1.0f), any(0.0f, 1.0f);
    int hits = 0, grazing = 0;
    for (int i = 0; i < 50000; ++i) {
        Box3 box;
        box.extend(Point3{coord(rng), coord(rng), coord(rng)});
        box.extend(Point3{coord(rng), coord(rng), coord(rng)});
        Ray ray{Point3{coord(rng), coord(rng), coord(rng)}, Vec3{unit(rng), unit(rng), unit(rng)},
                0.0f, kInfinity};
        if (i % 2 == 0) { // aim at a point of the box (or near it) to get many hits
            const Point3 target = box.lo + hadamard(Vec3{any(rng), any(rng), any(rng)} * 1.2f -
                                                        Vec3{0.1f, 0.1f, 0.1f},
                                                    box.diagonal());
            ray.direction = target - ray.origin;
        }
        for (int a = 0; a < 3; ++a) {
            const float r = any(rng);
            if (r < 0.2f) ray.direction[a] = r < 0.1f ? 0.0f : -0.0f;
            if (r > 0.9f) ray.origin[a] = r > 0.95f ? box.lo[a] : box.hi[a];
        }
        const int range = i % 3; // half line, line, segment-like window
        if (range == 1) ray.tmin = -kInfinity;
        if (range == 2) ray.tmax = 2.0f;

        const Interval got = intersect(box, ray);
        const Vec3 inv{1.0f / ray.direction.x, 1.0f / ray.direction.y, 1.0f / ray.direction.z};
        const Interval hot = intersect(box, ray, inv);
        ASSERT_TRUE(same_bits(got.enter, hot.enter) && same_bits(got.exit, hot.exit)) << i;

        Interval slabs{ray.tmin, ray.tmax};
        for (int a = 0; a < 3; ++a) {
            Vec3 n{};
            n[a] = 1.0f;
            const Interval s = intersect_slab(ray, n, -box.lo[a], -box.hi[a]);
            slabs = s.empty()
                        ? Interval{}
                        : Interval{std::max(slabs.enter, s.enter), std::min(slabs.exit, s.exit)};
        }
        ASSERT_EQ(got.empty(), slabs.empty()) << i;
        if (!got.empty()) {
            ASSERT_TRUE(got.enter == slabs.enter && got.exit == slabs.exit) << i;
        }

        const RefInterval ref = reference(box, ray);
        const double tol_enter = kBound * kEps * std::fabs(ref.enter);
        const double tol_exit = kBound * kEps * std::fabs(ref.exit);
        if (got.empty() != ref.empty()) {
            // Only a grazing reference interval may flip.
            ASSERT_LE(std::fabs(ref.exit - ref.enter), tol_enter + tol_exit) << i;
            ++grazing;
            continue;
        }
        if (got.empty()) continue;
        ++hits;
        if (std::isfinite(ref.enter))
            EXPECT_NEAR(got.enter, ref.enter, tol_enter) << i;
        else
            EXPECT_EQ(got.enter, ref.enter) << i;
        if (std::isfinite(ref.exit))
            EXPECT_NEAR(got.exit, ref.exit, tol_exit) << i;
        else
            EXPECT_EQ(got.exit, ref.exit) << i;
        for (float t : {got.enter, got.exit, 0.5f * (got.enter + got.exit)}) {
            if (!std::isfinite(t)) continue;
            for (int a = 0; a < 3; ++a) {
                const double p = double(ray.origin[a]) + double(t) * ray.direction[a];
                const double pad = kBound * kEps * (std::fabs(t * ray.direction[a]) + 8.0);
                EXPECT_GE(p, box.lo[a] - pad) << i;
                EXPECT_LE(p, box.hi[a] + pad) << i;
            }
        }
    }
    EXPECT_GT(hits, 5000);
    EXPECT_LT(grazing, 50); // out of 50000
    std::printf("box: %d hits, %d grazing flips of 50000\n", hits, grazing);
}

// A miss has no point inside the box: dense sampling of the window (clamped to a finite span
// around the box) never lands strictly inside the box shrunk by a small margin.
TEST(Box, RandomizedMissesHaveNoPointInside) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-4.0f, 4.0f), unit(-1.0f, 1.0f);
    int misses = 0;
    for (int i = 0; i < 2000; ++i) {
        Box3 box;
        box.extend(Point3{coord(rng), coord(rng), coord(rng)});
        box.extend(Point3{coord(rng), coord(rng), coord(rng)});
        const Ray ray = Ray::half_line(Point3{coord(rng), coord(rng), coord(rng)},
                                       Vec3{unit(rng), unit(rng), unit(rng)});
        if (!intersect(box, ray).empty()) continue;
        ++misses;
        const Box3 shrunk{box.lo + Vec3{1e-4f, 1e-4f, 1e-4f}, box.hi - Vec3{1e-4f, 1e-4f, 1e-4f}};
        const float span = 20.0f / length(ray.direction); // covers the coord cube from O
        for (int s = 0; s <= 4000; ++s)
            ASSERT_FALSE(shrunk.contains(ray.at(span * float(s) / 4000.0f))) << i << " " << s;
    }
    EXPECT_GT(misses, 500);
}
