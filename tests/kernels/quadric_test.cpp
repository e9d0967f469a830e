// General quadrics and the clipped shapes: analytic cases per constructor, defined results for
// bad input, and randomized property tests against an independent long-double solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack/quadric.hpp"

using namespace kdpack;

namespace {

using LD = long double;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// f from the ten coefficients, written term by term (not the library's factored form).
LD f_ref(const Quadric& q, LD x, LD y, LD z) {
    return LD(q.xx) * x * x + LD(q.yy) * y * y + LD(q.zz) * z * z + LD(q.xy) * x * y +
           LD(q.xz) * x * z + LD(q.yz) * y * z + LD(q.x) * x + LD(q.y) * y + LD(q.z) * z + q.k;
}
struct PointLD {
    LD x, y, z;
};
PointLD at_ref(const Ray& r, LD t) {
    return {r.origin.x + t * r.direction.x, r.origin.y + t * r.direction.y,
            r.origin.z + t * r.direction.z};
}
LD g_ref(const Quadric& q, const Ray& r, LD t) {
    const PointLD p = at_ref(r, t);
    return f_ref(q, p.x, p.y, p.z);
}
// Gradient by central differences of f_ref: independent of the library's gradient formula.
// (Exact for a quadratic up to rounding, whatever h is.)
PointLD grad_fd(const Quadric& q, PointLD p) {
    const LD h = 1e-3L;
    return {(f_ref(q, p.x + h, p.y, p.z) - f_ref(q, p.x - h, p.y, p.z)) / (2 * h),
            (f_ref(q, p.x, p.y + h, p.z) - f_ref(q, p.x, p.y - h, p.z)) / (2 * h),
            (f_ref(q, p.x, p.y, p.z + h) - f_ref(q, p.x, p.y, p.z - h)) / (2 * h)};
}
LD norm(PointLD v) {
    return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

// Real roots of g(t) = f(O + tD), from the polynomial recovered by sampling g at -1, 0, 1 and
// the textbook formula in long double (sorted; a double root appears twice). A discriminant
// negative only by rounding (relative 1e-12) counts as a tangent, so the comparison does not
// hinge on the last bits of a grazing ray.
std::vector<LD> reference_roots(const Quadric& q, const Ray& r) {
    const LD gm = g_ref(q, r, -1), g0 = g_ref(q, r, 0), gp = g_ref(q, r, 1);
    const LD a = (gp + gm) / 2 - g0, b = (gp - gm) / 2, c = g0;
    const LD scale = std::fabs(gp) + std::fabs(gm) + std::fabs(g0);
    if (std::fabs(a) <= 1e-15L * scale) {
        if (std::fabs(b) <= 1e-15L * scale) return {};
        return {-c / b};
    }
    LD disc = b * b - 4 * a * c;
    if (disc < 0 && disc > -1e-12L * (b * b + std::fabs(4 * a * c))) disc = 0;
    if (disc < 0) return {};
    const LD s = std::sqrt(disc);
    LD t0 = (-b - s) / (2 * a), t1 = (-b + s) / (2 * a);
    if (t0 > t1) std::swap(t0, t1);
    return {t0, t1};
}

// Distance-like residual |f(p)| / |grad f(p)| at the exact position of the float root.
LD residual(const Quadric& q, const Ray& r, float t) {
    const PointLD p = at_ref(r, t);
    const LD g = norm(grad_fd(q, p));
    const LD f = std::fabs(f_ref(q, p.x, p.y, p.z));
    return g > 0 ? f / g : f;
}
// The residual a correctly rounded float root can have: rounding t to float moves the point by
// up to eps/2 |t| |D|; 2 eps leaves 4x for the solve's own error and the first-order residual,
// with an absolute floor at the shapes' unit size. See docs/numerics.md, "Quadrics".
LD residual_tolerance(const Ray& r, float t) {
    return 2.0L * FLT_EPSILON * (std::fabs(t) * length(r.direction) + 1.0L);
}

struct NamedQuadric {
    const char* name;
    Quadric q;
};
std::vector<NamedQuadric> all_shapes() {
    return {
        {"sphere", Quadric::sphere({0.5f, -0.25f, 1.0f}, 1.5f)},
        {"ellipsoid", Quadric::ellipsoid({1.0f, 2.0f, 0.5f})},
        {"cylinder", Quadric::cylinder(1.25f)},
        {"cone", Quadric::cone(0.75f)},
        {"paraboloid", Quadric::elliptic_paraboloid(1.0f, 2.0f)},
        {"hyperboloid1", Quadric::hyperboloid_one_sheet({1.0f, 1.5f, 0.75f})},
        {"hyperboloid2", Quadric::hyperboloid_two_sheets({1.0f, 1.5f, 0.75f})},
        {"tapered0", Quadric::tapered_cylinder(0.0f)},
        {"tapered0.5", Quadric::tapered_cylinder(0.5f)},
        {"tapered2", Quadric::tapered_cylinder(2.0f)},
    };
}

void expect_roots(const QuadricRoots& got, std::vector<float> t, std::vector<Crossing> crossing,
                  bool inside_before, float tol = 1e-6f) {
    ASSERT_EQ(got.count, int(t.size()));
    for (int i = 0; i < got.count; ++i) {
        EXPECT_NEAR(got.t[i], t[i], tol * (1.0f + std::fabs(t[i]))) << "root " << i;
        EXPECT_EQ(got.crossing[i], crossing[i]) << "root " << i;
    }
    EXPECT_EQ(got.inside_before, inside_before);
}

constexpr Crossing kIn = Crossing::enter, kOut = Crossing::exit;

} // namespace

// --- constructors -----------------------------------------------------------------------------

TEST(Quadric, ConstructorsDescribeTheirSurfaces) {
    const Quadric tapered = Quadric::tapered_cylinder(0.5f);
    EXPECT_EQ(tapered.value({1, 0, 0}), 0.0);    // radius 1 at z = 0
    EXPECT_EQ(tapered.value({0, 0.5f, 1}), 0.0); // radius s at z = 1
    EXPECT_LT(tapered.value({0, 0, 0.5f}), 0.0); // the axis is inside
    EXPECT_EQ(Quadric::sphere({1, 2, 3}, 2).value({1, 2, 5}), 0.0);
    EXPECT_EQ(Quadric::ellipsoid({1, 2, 4}).value({0, 0, 4}), 0.0);
    EXPECT_EQ(Quadric::cone(2).value({2, 0, 1}), 0.0);
    EXPECT_EQ(Quadric::elliptic_paraboloid(1, 2).value({1, 2, 2}), 0.0);
    EXPECT_EQ(Quadric::hyperboloid_one_sheet({1, 1, 1}).value({1, 1, 1}), 0.0);
    EXPECT_EQ(Quadric::hyperboloid_two_sheets({1, 1, 1}).value({0, 0.75f, 1.25f}), 0.0);
    EXPECT_LT(Quadric::hyperboloid_two_sheets({1, 1, 1}).value({0, 0, 2}), 0.0); // in a bowl
}

TEST(Quadric, ConstructorsRejectBadParameters) {
    EXPECT_THROW(Quadric::sphere({0, 0, 0}, 0.0f), Error);
    EXPECT_THROW(Quadric::sphere({kNaN, 0, 0}, 1.0f), Error);
    EXPECT_THROW(Quadric::ellipsoid({1, -1, 1}), Error);
    EXPECT_THROW(Quadric::cylinder(kInfinity), Error);
    EXPECT_THROW(Quadric::cone(kNaN), Error);
    EXPECT_THROW(Quadric::elliptic_paraboloid(1, 0), Error);
    EXPECT_THROW(Quadric::hyperboloid_one_sheet({1, 1, 0}), Error);
    EXPECT_THROW(Quadric::tapered_cylinder(-0.1f), Error);
    EXPECT_THROW(BoundedQuadric::clipped(Quadric::cylinder(1), 1.0f, 1.0f), Error);
    EXPECT_THROW(BoundedQuadric::clipped(Quadric::cylinder(1), kNaN, 1.0f), Error);
    try {
        Quadric::cylinder(-2.0f);
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
    }
}

// --- analytic roots ---------------------------------------------------------------------------

TEST(QuadricRoots, Sphere) {
    const Quadric s = Quadric::sphere({0, 0, 1}, 1);
    expect_roots(intersect(s, Ray::half_line({0, 0, -4}, {0, 0, 1})), {4, 6}, {kIn, kOut}, false);
    expect_roots(intersect(s, Ray::half_line({2, 0, -4}, {0, 0, 1})), {}, {}, false);
    // Tangent: the double root twice, entering and leaving at once.
    expect_roots(intersect(s, Ray::half_line({1, 0, -4}, {0, 0, 1})), {5, 5}, {kIn, kOut}, false);
    // Origin inside: one root, an exit, and the ray starts inside.
    expect_roots(intersect(s, Ray::half_line({0, 0, 1}, {0, 0, 1})), {1}, {kOut}, true);
    // Behind the origin: nothing on the half line, both roots on the line.
    expect_roots(intersect(s, Ray::half_line({0, 0, 4}, {0, 0, 1})), {}, {}, false);
    expect_roots(intersect(s, Ray::line({0, 0, 4}, {0, 0, 1})), {-4, -2}, {kIn, kOut}, false);
    // Segment ending inside: the entry only; then the ray is inside up to the end.
    expect_roots(intersect(s, Ray::segment({0, 0, -4}, {0, 0, 1})), {0.8f}, {kIn}, false);
    // Segment entirely inside: no root, inside on the whole range.
    expect_roots(intersect(s, Ray::segment({0, 0, 0.5f}, {0, 0, 1.5f})), {}, {}, true);
}

TEST(QuadricRoots, Ellipsoid) {
    const Quadric e = Quadric::ellipsoid({1, 2, 3});
    expect_roots(intersect(e, Ray::half_line({0, -5, 0}, {0, 1, 0})), {3, 7}, {kIn, kOut}, false);
    expect_roots(intersect(e, Ray::half_line({0, 0, -5}, {0, 0, 2})), {1, 4}, {kIn, kOut}, false);
    expect_roots(intersect(e, Ray::half_line({1.01f, 0, -5}, {0, 0, 1})), {}, {}, false);
}

TEST(QuadricRoots, Cylinder) {
    const Quadric c = Quadric::cylinder(1);
    expect_roots(intersect(c, Ray::half_line({-5, 0, 3}, {1, 0, 0})), {4, 6}, {kIn, kOut}, false);
    // Parallel to the axis: f is constant along the ray (a = b = 0).
    expect_roots(intersect(c, Ray::line({0.5f, 0, 0}, {0, 0, 1})), {}, {}, true);
    expect_roots(intersect(c, Ray::line({2, 0, 0}, {0, 0, 1})), {}, {}, false);
    expect_roots(intersect(c, Ray::line({1, 0, 0}, {0, 0, 1})), {}, {}, false); // in the surface
    // Nearly parallel: a tiny, the near root must stay accurate (the far one is out of range).
    const Ray steep = Ray::half_line({0, 0, 0}, {1e-6f, 0, 1});
    const QuadricRoots r = intersect(c, steep);
    ASSERT_EQ(r.count, 1);
    EXPECT_NEAR(r.t[0], 1e6f, 1.0f);
    EXPECT_EQ(r.crossing[0], kOut);
    EXPECT_TRUE(r.inside_before);
    // Tangent to the side.
    expect_roots(intersect(c, Ray::half_line({-5, 1, 0}, {1, 0, 0})), {5, 5}, {kIn, kOut}, false);
}

TEST(QuadricRoots, ConeIsNotConvex) {
    const Quadric c = Quadric::cone(1); // x^2 + y^2 = z^2
    expect_roots(intersect(c, Ray::half_line({-5, 0, 2}, {1, 0, 0})), {3, 7}, {kIn, kOut}, false);
    // Along the axis, through the apex: inside everywhere but the apex (a < 0, double root).
    expect_roots(intersect(c, Ray::half_line({0, 0, -5}, {0, 0, 1})), {5, 5}, {kOut, kIn}, true);
    // Crossing both nappes: leaves the lower one, enters the upper one.
    expect_roots(intersect(c, Ray::half_line({0.5f, 0, -5}, {0, 0, 1})), {4.5f, 5.5f}, {kOut, kIn},
                 true);
    // Parallel to a generator: a == 0, the linear case, one root.
    expect_roots(intersect(c, Ray::line({0, 0, 1}, {1, 0, 1})), {-0.5f}, {kIn}, false);
}

TEST(QuadricRoots, Paraboloid) {
    const Quadric p = Quadric::elliptic_paraboloid(1, 1); // z = x^2 + y^2, inside above
    // Down the axis: a == 0, linear, leaving the bowl at the vertex.
    expect_roots(intersect(p, Ray::half_line({0, 0, 5}, {0, 0, -1})), {5}, {kOut}, true);
    expect_roots(intersect(p, Ray::half_line({-3, 0, 1}, {1, 0, 0})), {2, 4}, {kIn, kOut}, false);
    expect_roots(intersect(p, Ray::half_line({-3, 0, -1}, {1, 0, 0})), {}, {}, false);
    // Nearly down the axis: a = eps^2 is tiny next to b and c, so -b + sqrt(b^2 - 4ac) would
    // cancel even in double (relative error ~1e-16 / eps^2 = 1e-4 here); t = c / q does not.
    const float eps = 1e-6f;
    const Ray steep = Ray::line({0, 0, 1}, {eps, 0, -1});
    const std::vector<LD> ref = reference_roots(p, steep);
    ASSERT_EQ(ref.size(), 2u);
    const QuadricRoots got = intersect(p, steep);
    ASSERT_EQ(got.count, 2);
    EXPECT_NEAR(got.t[0], double(ref[0]), 1e-6 * std::fabs(double(ref[0]))); // ~ -1e12
    EXPECT_NEAR(got.t[1], double(ref[1]), 2 * FLT_EPSILON);                  // ~ 1
    EXPECT_EQ(got.crossing[1], kOut);
}

TEST(QuadricRoots, HyperboloidOneSheet) {
    const Quadric h = Quadric::hyperboloid_one_sheet({1, 1, 1}); // x^2 + y^2 - z^2 = 1
    expect_roots(intersect(h, Ray::half_line({-5, 0, 0}, {1, 0, 0})), {4, 6}, {kIn, kOut}, false);
    // Along the axis: always inside the sheet.
    expect_roots(intersect(h, Ray::line({0, 0, -5}, {0, 0, 1})), {}, {}, true);
    // Parallel to the axis at x = 2: inside (flared part), out through the waist, back in.
    const float r3 = std::sqrt(3.0f);
    expect_roots(intersect(h, Ray::half_line({2, 0, -5}, {0, 0, 1})), {5 - r3, 5 + r3}, {kOut, kIn},
                 true);
}

TEST(QuadricRoots, HyperboloidTwoSheets) {
    const Quadric h = Quadric::hyperboloid_two_sheets({1, 1, 1}); // z^2 - x^2 - y^2 = 1
    expect_roots(intersect(h, Ray::half_line({0, 0, -5}, {0, 0, 1})), {4, 6}, {kOut, kIn}, true);
    expect_roots(intersect(h, Ray::line({-5, 0, 0}, {1, 0, 0})), {}, {}, false); // between
    // From inside the upper bowl upwards: never leaves.
    expect_roots(intersect(h, Ray::half_line({0, 0, 2}, {0.1f, 0, 1})), {}, {}, true);
}

TEST(QuadricRoots, RangeLimits) {
    const Quadric c = Quadric::cylinder(1);
    Ray r = Ray::half_line({-5, 0, 0}, {1, 0, 0});
    r.tmax = 4.0f; // ends exactly on the entry: closed range keeps it
    expect_roots(intersect(c, r), {4}, {kIn}, false);
    r.tmax = 3.999f;
    expect_roots(intersect(c, r), {}, {}, false);
    r.tmin = 4.5f;
    r.tmax = 5.5f; // range strictly inside the cylinder
    expect_roots(intersect(c, r), {}, {}, true);
    r.tmin = 6.0f;
    r.tmax = kInfinity; // starts on the exit
    expect_roots(intersect(c, r), {6}, {kOut}, true);
    r.tmin = 6.5f;
    expect_roots(intersect(c, r), {}, {}, false);
}

TEST(QuadricRoots, BadInputIsDefined) {
    const Quadric c = Quadric::cylinder(1);
    const Ray good = Ray::half_line({-5, 0, 0}, {1, 0, 0});
    ASSERT_EQ(intersect(c, good).count, 2);
    auto with = [&](auto edit) {
        Ray r = good;
        edit(r);
        return intersect(c, r);
    };
    EXPECT_EQ(with([](Ray& r) { r.origin.y = kNaN; }).count, 0);
    EXPECT_EQ(with([](Ray& r) { r.direction.x = kInfinity; }).count, 0);
    EXPECT_EQ(with([](Ray& r) { r.tmin = kNaN; }).count, 0);
    EXPECT_EQ(with([](Ray& r) { r.tmax = kNaN; }).count, 0);
    EXPECT_EQ(with([](Ray& r) { r.tmin = 2, r.tmax = 1; }).count, 0);
    // Zero direction: f constant, no root, the state is the origin's.
    EXPECT_EQ(with([](Ray& r) { r.direction = {0, 0, 0}; }).count, 0);
    EXPECT_TRUE(intersect(c, Ray::half_line({0, 0, 0}, {0, 0, 0})).inside_before);
    Quadric bad = c;
    bad.xy = kNaN;
    EXPECT_EQ(intersect(bad, good).count, 0);
    // Huge but finite coordinates: everything stays finite in double.
    const QuadricRoots huge = intersect(c, Ray::half_line({-3e38f, 0, 0}, {3e38f, 0, 0}));
    ASSERT_EQ(huge.count, 2);
    EXPECT_TRUE(std::isfinite(huge.t[0]) && std::isfinite(huge.t[1]));
    // Roots beyond the float range are dropped, never reported as inf.
    const QuadricRoots far = intersect(c, Ray::half_line({-2e38f, 0, 0}, {1e-10f, 0, 0}));
    EXPECT_EQ(far.count, 0);
    EXPECT_FALSE(far.inside_before);
}

TEST(QuadricNormal, GradientDirectionAndSingularPoint) {
    const Quadric s = Quadric::sphere({1, 0, 0}, 2);
    const Vec3 n = quadric_normal(s, {1, 2, 0});
    EXPECT_NEAR(n.x, 0.0f, 1e-7f);
    EXPECT_NEAR(n.y, 1.0f, 1e-7f);
    const Vec3 cone = quadric_normal(Quadric::cone(1), {1, 0, 1});
    EXPECT_NEAR(cone.x, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(cone.z, -std::sqrt(0.5f), 1e-6f);
    EXPECT_EQ(quadric_normal(Quadric::cone(1), {0, 0, 0}), (Vec3{0, 0, 0})); // the apex
}

// Ray origins 1e4 away from a small sphere and a thin cylinder in their object frame: the
// double substitution keeps the hits that float b^2 - 4ac loses (sphere_test shows that loss
// for the float kernel). (The shapes themselves must stay near their frame's origin: a float
// constant term |C|^2 - r^2 for a sphere 1e4 away would be rounded by ~4, see numerics.md.)
TEST(QuadricRoots, DistantRayOrigins) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const Quadric sphere = Quadric::sphere({0, 0, 0}, 0.5f);
    const Quadric cylinder = Quadric::cylinder(0.5f);
    for (int i = 0; i < 500; ++i) {
        const Point3 origin{1e4f * u(rng), 1e4f * u(rng), 1e4f};
        const Point3 target{0.25f * u(rng), 0.25f * u(rng), 0.25f * u(rng)}; // |.| < 0.87 r
        const Ray r = Ray::half_line(origin, target - origin);
        for (const Quadric* q : {&sphere, &cylinder}) {
            const QuadricRoots got = intersect(*q, r);
            ASSERT_EQ(got.count, 2) << i;
            for (int k = 0; k < 2; ++k)
                EXPECT_LE(residual(*q, r, got.t[k]), residual_tolerance(r, got.t[k])) << i;
        }
    }
}

// --- randomized properties ---------------------------------------------------------------------

// For every shape and many random rays and ranges: each reported root is in range and on the
// surface; the normal there is unit and perpendicular to the surface (zero directional
// derivative of f along it, by finite differences); every well-separated reference root in the
// range is reported, every reported root is a reference root (so a miss really has no root in
// range); and the inside/outside state agrees with the sign of f between the roots.
TEST(QuadricRoots, RandomRaysAgainstLongDoubleReference) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int reported = 0, empty = 0;
    double worst_residual = 0, worst_tangent = 0; // ratios to the asserted bounds
    for (const NamedQuadric& shape : all_shapes()) {
        const Quadric& q = shape.q;
        for (int i = 0; i < 3000; ++i) {
            Ray r;
            r.origin = {4 * u(rng), 4 * u(rng), 4 * u(rng)};
            const Vec3 aim = i % 2 ? Point3{0, 0, 0.5f} - r.origin : Vec3{u(rng), u(rng), u(rng)};
            r.direction = (aim + Vec3{u(rng), u(rng), u(rng)}) * (0.2f + 2.0f * (u(rng) + 1));
            if (length_squared(r.direction) < 1e-4f) continue;
            if (i % 3 == 1) r.tmin = -kInfinity;
            if (i % 3 == 2) {
                r.tmin = u(rng);
                r.tmax = r.tmin + 2.0f * (u(rng) + 1.0f);
            }
            const QuadricRoots got = intersect(q, r);
            const std::vector<LD> ref = reference_roots(q, r);
            SCOPED_TRACE(testing::Message() << shape.name << " ray " << i);
            got.count ? ++reported : ++empty;

            for (int k = 0; k < got.count; ++k) {
                const float t = got.t[k];
                ASSERT_TRUE(r.contains(t));
                if (k) {
                    ASSERT_LE(got.t[k - 1], t);
                }
                EXPECT_LE(residual(q, r, t), residual_tolerance(r, t));
                worst_residual =
                    std::max(worst_residual, double(residual(q, r, t) / residual_tolerance(r, t)));
                // Each reported root matches a reference root.
                const LD tol = 1e-4L * (1 + std::fabs(t));
                EXPECT_TRUE(std::any_of(ref.begin(), ref.end(),
                                        [&](LD x) { return std::fabs(x - t) <= tol; }));
                // The normal at the float point: unit, and f does not change along the tangent
                // plane it defines.
                const Point3 pf = r.at(t);
                const PointLD p{pf.x, pf.y, pf.z};
                const Vec3 n = quadric_normal(q, pf);
                const LD g = norm(grad_fd(q, p));
                if (g < 1e-3L) continue; // near the apex: no well-defined tangent plane
                EXPECT_NEAR(length(n), 1.0f, 1e-6f);
                const Vec3 t1 =
                    normalize(cross(n, std::fabs(n.x) < 0.8f ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
                const Vec3 t2 = cross(n, t1);
                const PointLD gp = grad_fd(q, p);
                for (Vec3 tangent : {t1, t2}) {
                    const LD along = gp.x * tangent.x + gp.y * tangent.y + gp.z * tangent.z;
                    EXPECT_LE(std::fabs(along), 1e-6L * g);
                    worst_tangent = std::max(worst_tangent, double(std::fabs(along) / g / 1e-6L));
                }
            }

            // Each reference root well inside the range, and not half of a near-double root
            // (where float may or may not see the pair), is reported.
            for (size_t k = 0; k < ref.size(); ++k) {
                const LD x = ref[k];
                const LD margin = 1e-4L * (1 + std::fabs(x));
                if (!(x > LD(r.tmin) + margin && x < LD(r.tmax) - margin)) continue;
                if (ref.size() == 2 && std::fabs(ref[1] - ref[0]) < 1e-3L * (1 + std::fabs(x)))
                    continue;
                EXPECT_TRUE(std::any_of(got.t.begin(), got.t.begin() + got.count,
                                        [&](float t) { return std::fabs(t - x) <= margin; }))
                    << "lost root " << double(x);
            }

            // Inside/outside state between the reported roots matches the sign of f.
            std::vector<LD> cuts{r.tmin};
            for (int k = 0; k < got.count; ++k)
                cuts.push_back(got.t[k]);
            cuts.push_back(r.tmax);
            bool inside = got.inside_before;
            for (size_t k = 0; k + 1 < cuts.size(); ++k) {
                const LD lo = cuts[k], hi = cuts[k + 1];
                LD mid = std::isinf(lo) && std::isinf(hi) ? 0
                         : std::isinf(lo)                 ? hi - 1 - std::fabs(hi)
                         : std::isinf(hi)                 ? lo + 1 + std::fabs(lo)
                                                          : (lo + hi) / 2;
                if (k > 0 && k + 1 < cuts.size() - 1 && hi - lo < 1e-3L) { // tangent pair
                    inside = !inside;
                    continue;
                }
                const LD f = g_ref(q, r, mid);
                const PointLD pm = at_ref(r, mid);
                if (std::fabs(f) > 1e-4L * (1 + norm(grad_fd(q, pm)))) {
                    EXPECT_EQ(inside, f < 0) << "piece " << k << " f " << double(f);
                }
                if (k < size_t(got.count)) {
                    EXPECT_EQ(got.crossing[k], inside ? kOut : kIn);
                }
                inside = !inside;
            }
        }
    }
    std::printf("quadric roots: %d rays with roots, %d without; worst residual %.3f and worst "
                "tangential gradient %.3f of their bounds\n",
                reported, empty, worst_residual, worst_tangent);
    EXPECT_GT(reported, 5000);
    EXPECT_GT(empty, 3000);
}

// --- bounded shapes ---------------------------------------------------------------------------

namespace {
void expect_hit(const QuadricHit& h, float t, QuadricPart part, Vec3 normal, float tol = 1e-5f) {
    ASSERT_TRUE(h.valid());
    EXPECT_NEAR(h.t, t, tol * (1 + std::fabs(t)));
    EXPECT_EQ(h.part, part);
    EXPECT_NEAR(h.normal.x, normal.x, tol);
    EXPECT_NEAR(h.normal.y, normal.y, tol);
    EXPECT_NEAR(h.normal.z, normal.z, tol);
}
} // namespace

TEST(TaperedCylinder, CapsAndSidesForSeveralS) {
    for (float s : {0.0f, 0.25f, 0.5f, 1.0f, 2.0f}) {
        SCOPED_TRACE(testing::Message() << "s = " << s);
        const BoundedQuadric shape = BoundedQuadric::tapered_cylinder(s);
        const float m = s - 1.0f;
        // Up the axis: the bottom cap (radius 1) for every s.
        expect_hit(intersect(shape, Ray::half_line({0, 0, -5}, {0, 0, 1})), 5,
                   QuadricPart::bottom_cap, {0, 0, -1});
        // Off-axis through the bottom cap near its rim.
        expect_hit(intersect(shape, Ray::half_line({0.95f, 0, -2}, {0, 0, 1})), 2,
                   QuadricPart::bottom_cap, {0, 0, -1});
        // Horizontally at z = 0.5: the side where the radius is 1 + m / 2; outward normal
        // (x, y, -m r) / |...|, tilted up for a narrowing shape.
        const float r = 1.0f + 0.5f * m;
        const Vec3 side = normalize(Vec3{-1, 0, -m});
        expect_hit(intersect(shape, Ray::half_line({-5, 0, 0.5f}, {1, 0, 0})), 5 - r,
                   QuadricPart::side, side);
        // From inside outwards: the exit, normal facing along the ray.
        expect_hit(intersect(shape, Ray::half_line({0, 0, 0.5f}, {1, 0, 0})), r, QuadricPart::side,
                   normalize(Vec3{1, 0, -m}));
        // Above and below the slab: the unclipped surface is there (for s = 0 the second
        // nappe, for s = 1 the infinite cylinder), the clipped shape is not.
        const Ray above = Ray::line({-5, 0, 1.5f}, {1, 0, 0});
        EXPECT_GT(intersect(shape.surface, above).count, 0);
        EXPECT_FALSE(intersect(shape, above).valid());
        EXPECT_FALSE(intersect(shape, Ray::line({-5, 0, -0.5f}, {1, 0, 0})).valid());
        if (s > 0) {
            // Down the axis: the top cap of radius s.
            expect_hit(intersect(shape, Ray::half_line({0, 0, 5}, {0, 0, -1})), 4,
                       QuadricPart::top_cap, {0, 0, 1});
            // From inside, up through the top cap.
            expect_hit(intersect(shape, Ray::half_line({0, 0, 0.5f}, {0, 0, 2})), 0.25f,
                       QuadricPart::top_cap, {0, 0, 1});
            // Just outside the top cap's rim, coming down: the narrowing side below (s < 1), or
            // nothing at all (s >= 1: the top is the widest part).
            const QuadricHit past = intersect(shape, Ray::half_line({1.01f * s, 0, 5}, {0, 0, -1}));
            EXPECT_EQ(past.part, s < 1 ? QuadricPart::side : QuadricPart::none);
        }
    }
}

TEST(TaperedCylinder, ConeApex) {
    const BoundedQuadric cone = BoundedQuadric::tapered_cylinder(0.0f); // apex at (0, 0, 1)
    // Down the axis onto the apex: a double root there; the gradient vanishes, so the normal
    // faces the ray (here +z, which is also the degenerate top cap's normal).
    const QuadricHit top = intersect(cone, Ray::half_line({0, 0, 5}, {0, 0, -1}));
    ASSERT_TRUE(top.valid());
    EXPECT_FLOAT_EQ(top.t, 4.0f);
    EXPECT_EQ(top.normal, (Vec3{0, 0, 1}));
    // Grazing the apex from outside (the ray is outside the cone everywhere else).
    const Ray graze = Ray::half_line({-2, 0, 2}, {1, 0, -0.5f});
    const QuadricHit g = intersect(cone, graze);
    ASSERT_TRUE(g.valid());
    EXPECT_FLOAT_EQ(g.t, 2.0f);
    EXPECT_NEAR(length(g.normal), 1.0f, 1e-6f);
    EXPECT_LT(dot(g.normal, graze.direction), 0.0f);
    // Through the apex into the cone: first hit is the apex; starting just after it, the
    // bottom cap.
    Ray into = Ray::half_line({-0.25f, 0, 2}, {0.25f, 0, -1});
    const QuadricHit apex = intersect(cone, into);
    ASSERT_TRUE(apex.valid());
    EXPECT_FLOAT_EQ(apex.t, 1.0f);
    EXPECT_EQ(apex.part, QuadricPart::side);
    into.tmin = 1.01f;
    expect_hit(intersect(cone, into), 2.0f, QuadricPart::bottom_cap, {0, 0, -1});
    // Apex normal and fallback are never NaN.
    EXPECT_TRUE(is_finite(apex.normal));
}

TEST(BoundedQuadric, FiniteCylinderRangesAndParallelRays) {
    const BoundedQuadric c = BoundedQuadric::finite_cylinder(1, -1, 2);
    // Parallel to the axis, inside: no side root, the caps close it.
    expect_hit(intersect(c, Ray::half_line({0.5f, 0, -3}, {0, 0, 1})), 2, QuadricPart::bottom_cap,
               {0, 0, -1});
    expect_hit(intersect(c, Ray::half_line({0.5f, 0, 0}, {0, 0, 1})), 2, QuadricPart::top_cap,
               {0, 0, 1});
    // Parallel, outside: miss.
    EXPECT_FALSE(intersect(c, Ray::line({1.5f, 0, 0}, {0, 0, 1})).valid());
    // Line: the first hit is behind the origin.
    expect_hit(intersect(c, Ray::line({0, 0, 0}, {1, 0, 0})), -1, QuadricPart::side, {-1, 0, 0});
    // Segment too short, then long enough.
    EXPECT_FALSE(intersect(c, Ray::segment({-3, 0, 0}, {-1.5f, 0, 0})).valid());
    expect_hit(intersect(c, Ray::segment({-3, 0, 0}, {-1, 0, 0})), 1, QuadricPart::side,
               {-1, 0, 0});
    // A rim hit, side and top cap both exactly at t = 1: the side wins the tie.
    const QuadricHit rim = intersect(c, Ray::half_line({-2, 0, 3}, {1, 0, -1}));
    ASSERT_TRUE(rim.valid());
    EXPECT_EQ(rim.t, 1.0f);
    EXPECT_EQ(rim.part, QuadricPart::side);
    // Bad input: a miss.
    EXPECT_FALSE(intersect(c, Ray::half_line({kNaN, 0, 0}, {1, 0, 0})).valid());
    EXPECT_FALSE(intersect(c, Ray::half_line({-3, 0, 0}, {0, 0, 0})).valid());
    BoundedQuadric inverted = c;
    std::swap(inverted.zmin, inverted.zmax);
    EXPECT_FALSE(intersect(inverted, Ray::half_line({-3, 0, 0}, {1, 0, 0})).valid());
}

TEST(BoundedQuadric, ClippedParaboloidAndHyperboloids) {
    // Paraboloid bowl z <= 4: closed by a disc of radius 2 at z = 4; the bottom "cap" at z = 0
    // is the vertex point.
    const BoundedQuadric bowl =
        BoundedQuadric::clipped(Quadric::elliptic_paraboloid(1, 1), 0.0f, 4.0f);
    expect_hit(intersect(bowl, Ray::half_line({1, 0, 9}, {0, 0, -1})), 5, QuadricPart::top_cap,
               {0, 0, 1});
    expect_hit(intersect(bowl, Ray::half_line({1, 0, -3}, {0, 0, 1})), 4, QuadricPart::side,
               normalize(Vec3{2, 0, -1}));
    EXPECT_FALSE(intersect(bowl, Ray::half_line({2.5f, 0, 9}, {0, 0, -1})).valid());
    // Hyperboloid of two sheets cut to |z| <= 2: two closed bowls with caps of radius sqrt(3).
    const BoundedQuadric two =
        BoundedQuadric::clipped(Quadric::hyperboloid_two_sheets({1, 1, 1}), -2.0f, 2.0f);
    expect_hit(intersect(two, Ray::half_line({0, 0, -5}, {0, 0, 1})), 3, QuadricPart::bottom_cap,
               {0, 0, -1});
    expect_hit(intersect(two, Ray::half_line({0, 0, 0}, {0, 0, 1})), 1, QuadricPart::side,
               {0, 0, -1});
    // Hyperboloid of one sheet cut to |z| <= 1: the waisted tube, caps of radius sqrt(2).
    const BoundedQuadric one =
        BoundedQuadric::clipped(Quadric::hyperboloid_one_sheet({1, 1, 1}), -1.0f, 1.0f);
    expect_hit(intersect(one, Ray::half_line({1.2f, 0, 5}, {0, 0, -1})), 4, QuadricPart::top_cap,
               {0, 0, 1});
    // At x = 1.2 the ray goes down through the cap into the tube and out its waist side.
    Ray down = Ray::half_line({1.2f, 0, 5}, {0, 0, -1});
    down.tmin = 4.01f;
    const float zout = std::sqrt(1.2f * 1.2f - 1.0f);
    expect_hit(intersect(one, down), 5 - zout, QuadricPart::side, normalize(Vec3{1.2f, 0, -zout}));
    // Unbounded ends: no caps, just the quadric with shape-level hits.
    const BoundedQuadric whole =
        BoundedQuadric::clipped(Quadric::sphere({0, 0, 0}, 1), -kInfinity, kInfinity);
    expect_hit(intersect(whole, Ray::half_line({0, 0, -5}, {0, 0, 1})), 4, QuadricPart::side,
               {0, 0, -1});
}

// Random rays against tapered cylinders of random s and a finite cylinder: a reported hit lies
// on the side (on the surface, z within the slab) or on a cap (z on the plane, inside the
// cross-section), has a unit normal, and no candidate found by an independent long-double
// search of the side roots and the two cap planes comes earlier; a miss has no candidate.
TEST(BoundedQuadric, RandomRaysAgainstLongDoubleCandidates) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0, misses = 0, undecided = 0;
    double worst_residual = 0;
    for (int i = 0; i < 20000; ++i) {
        const float s = i % 5 == 0 ? 0.0f : (i % 5 == 1 ? 1.0f : u(rng) + 1.0f);
        const BoundedQuadric shape = i % 7 == 0
                                         ? BoundedQuadric::finite_cylinder(0.75f, -0.5f, 1.5f)
                                         : BoundedQuadric::tapered_cylinder(s);
        const Quadric& q = shape.surface;
        Ray r;
        r.origin = {3 * u(rng), 3 * u(rng), 3 * u(rng)};
        const Vec3 aim = Point3{0, 0, 0.5f} - r.origin + 0.8f * Vec3{u(rng), u(rng), u(rng)};
        r.direction = aim * (0.5f + (u(rng) + 1));
        if (i % 4 == 1) r.tmin = -kInfinity;
        SCOPED_TRACE(testing::Message() << "ray " << i << " s " << s);

        // Candidates in long double: side roots in the slab, cap points inside the solid.
        const LD zlo = shape.zmin, zhi = shape.zmax;
        const LD slab_margin = 1e-4L;
        LD first = std::numeric_limits<LD>::infinity();
        bool decisive = true; // false when the first candidate is within a margin of an edge
        auto consider = [&](LD t, LD edge_distance) {
            const LD range_margin = 1e-4L * (1 + std::fabs(t));
            if (std::fabs(t - r.tmin) < range_margin || std::fabs(t - r.tmax) < range_margin)
                decisive = false; // the range end: either side of it is correct
            if (!(t >= r.tmin && t <= r.tmax)) return;
            if (edge_distance < slab_margin) {
                decisive = false; // a rim or a range end: either answer is correct
                return;
            }
            first = std::min(first, t);
        };
        const std::vector<LD> side_roots = reference_roots(q, r);
        if (side_roots.size() == 2 && side_roots[1] - side_roots[0] < 1e-3L) decisive = false;
        for (LD t : side_roots) {
            const LD z = at_ref(r, t).z;
            if (z >= zlo - slab_margin && z <= zhi + slab_margin)
                consider(t, std::min(z - zlo, zhi - z));
        }
        for (LD z0 : {zlo, zhi}) {
            if (r.direction.z == 0) continue;
            const LD t = (z0 - r.origin.z) / LD(r.direction.z);
            const PointLD p = at_ref(r, t);
            const LD f = f_ref(q, p.x, p.y, z0);
            if (f <= 1e-4L) consider(t, -f); // f near 0: the cap's rim
        }

        const QuadricHit hit = intersect(shape, r);
        hit.valid() ? ++hits : ++misses;
        if (hit.valid()) {
            ASSERT_TRUE(r.contains(hit.t));
            EXPECT_NEAR(length(hit.normal), 1.0f, 1e-5f);
            const PointLD p = at_ref(r, hit.t);
            if (hit.part == QuadricPart::side) {
                EXPECT_LE(residual(q, r, hit.t), residual_tolerance(r, hit.t));
                worst_residual = std::max(
                    worst_residual, double(residual(q, r, hit.t) / residual_tolerance(r, hit.t)));
                EXPECT_GE(p.z, zlo - 1e-5L);
                EXPECT_LE(p.z, zhi + 1e-5L);
            } else {
                const LD z0 = hit.part == QuadricPart::bottom_cap ? zlo : zhi;
                EXPECT_NEAR(double(p.z), double(z0), 1e-5 * (1 + std::fabs(hit.t)));
                EXPECT_LE(f_ref(q, p.x, p.y, z0), 1e-4L);
            }
        }
        if (!decisive) ++undecided;
        if (decisive) {
            if (std::isinf(first)) {
                EXPECT_FALSE(hit.valid()) << "hit at " << hit.t << " with no candidate";
            } else {
                ASSERT_TRUE(hit.valid()) << "lost hit at " << double(first);
                EXPECT_NEAR(double(hit.t), double(first), 1e-4 * (1 + std::fabs(double(first))));
            }
        }
    }
    std::printf("bounded quadrics: %d hits, %d misses, %d near a rim/range end/tangency not "
                "compared; worst side residual %.3f of the bound\n",
                hits, misses, undecided, worst_residual);
    EXPECT_GT(hits, 5000);
    EXPECT_GT(misses, 2000);
    EXPECT_LT(undecided, 1000); // the comparison covers almost every ray
}
