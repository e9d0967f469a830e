#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "kdpack/polygon.hpp"

using namespace kdpack;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kEps = std::numeric_limits<float>::epsilon();

const std::vector<Point3> kSquare{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}; // CCW from +z
// Concave L: the unit square (1..2) x (1..2) is cut out of (0..2) x (0..2); area 3.
const std::vector<Point3> kL{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};

std::vector<Point3> translated(const std::vector<Point3>& poly, Vec3 by) {
    std::vector<Point3> out;
    for (const Point3& p : poly)
        out.push_back(p + by);
    return out;
}

/// Rigid rotation taking the XY plane to the plane spanned by e1, e2 (orthonormal).
std::vector<Point3> placed(const std::vector<Point3>& flat, Point3 origin, Vec3 e1, Vec3 e2) {
    std::vector<Point3> out;
    for (const Point3& p : flat)
        out.push_back(origin + p.x * e1 + p.y * e2);
    return out;
}

bool inside_xy(const std::vector<Point3>& poly, float x, float y) {
    return contains_projected(poly, 2, Point3{x, y, 0});
}

} // namespace

TEST(Polygon, NewellNormalAndArea) {
    EXPECT_EQ(newell_normal(kSquare), (Vec3{0, 0, 2}));
    EXPECT_EQ(area(kSquare), 1.0f);
    EXPECT_EQ(projected_signed_area(kSquare, 2), 1.0f);
    EXPECT_EQ(projected_signed_area(kSquare, 0), 0.0f);
    std::vector<Point3> reversed(kSquare.rbegin(), kSquare.rend());
    EXPECT_EQ(newell_normal(reversed), (Vec3{0, 0, -2}));
    EXPECT_EQ(projected_signed_area(reversed, 2), -1.0f);
    EXPECT_EQ(area(reversed), 1.0f);
    EXPECT_EQ(newell_normal(kL), (Vec3{0, 0, 6}));
    EXPECT_EQ(area(kL), 3.0f);
    // A triangle agrees with |cross| / 2; collinear extra vertices change nothing.
    const std::vector<Point3> tri{{0, 0, 0}, {4, 0, 0}, {0, 3, 0}};
    EXPECT_EQ(area(tri), 6.0f);
    const std::vector<Point3> tri_with_midpoints{{0, 0, 0},    {2, 0, 0}, {4, 0, 0},
                                                 {2, 1.5f, 0}, {0, 3, 0}, {0, 1, 0}};
    EXPECT_EQ(area(tri_with_midpoints), 6.0f);
    EXPECT_EQ(newell_normal(tri_with_midpoints), (Vec3{0, 0, 12}));
}

TEST(Polygon, AreaOfTiltedPlanesIsScaledBack) {
    // The L in the plane spanned by two orthonormal vectors with all components non-zero;
    // the projection along the dominant axis foreshortens it, |N| / |N_k| undoes that.
    const Vec3 e1 = normalize(Vec3{1, 2, 2}), e2 = normalize(Vec3{2, 1, -2});
    const std::vector<Point3> tilted = placed(kL, Point3{0.3f, -1.2f, 5.0f}, e1, e2);
    EXPECT_NEAR(area(tilted), 3.0f, 3e-6f);
    EXPECT_NEAR(0.5f * length(newell_normal(tilted)), 3.0f, 3e-6f);
    const Vec3 unit_n = normalize(newell_normal(tilted)), expected = normalize(cross(e1, e2));
    EXPECT_NEAR(dot(unit_n, expected), 1.0f, 1e-6f);
}

TEST(Polygon, FarFromTheOriginLosesNothing) {
    // Dyadic coordinates stay exact under the translation, and every loop works relative to
    // the first vertex, so the results are bit-identical.
    const std::vector<Point3> tilted{
        {0, 0, 0}, {1, 0.5f, 0.25f}, {0.75f, 1, 0.5f}, {0.25f, 1, 0.5f}};
    const std::vector<Point3> far = translated(tilted, Vec3{65536, -65536, 65536});
    EXPECT_EQ(area(far), area(tilted));
    EXPECT_EQ(newell_normal(far), newell_normal(tilted));
    EXPECT_GT(area(tilted), 0.0f);
}

TEST(Polygon, DegenerateInputs) {
    const std::vector<Point3> none, one{{1, 2, 3}}, two{{0, 0, 0}, {1, 0, 0}};
    const std::vector<Point3> collinear{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    const std::vector<Point3> repeated{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
    const std::vector<Point3> nan{{0, 0, 0}, {1, 0, 0}, {1, kNaN, 0}, {0, 1, 0}};
    const std::vector<Point3> inf{{0, 0, 0}, {kInfinity, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Ray down = Ray::line(Point3{0.5f, 0.5f, 1}, Vec3{0, 0, -1});
    for (const auto* poly : {&none, &one, &two, &collinear, &repeated, &nan, &inf}) {
        EXPECT_EQ(area(*poly), 0.0f);
        EXPECT_FALSE(intersect(*poly, down));
        EXPECT_FALSE(contains_projected(*poly, 2, Point3{0.5f, 0.5f, 0}));
    }
    EXPECT_EQ(newell_normal(two), (Vec3{}));
    EXPECT_EQ(newell_normal(collinear), (Vec3{}));
    EXPECT_EQ(projected_signed_area(two, 2), 0.0f);
}

TEST(Polygon, ContainmentOfAConcavePolygon) {
    EXPECT_TRUE(inside_xy(kL, 0.5f, 0.5f));
    EXPECT_TRUE(inside_xy(kL, 1.5f, 0.5f));
    EXPECT_TRUE(inside_xy(kL, 0.5f, 1.5f));
    EXPECT_FALSE(inside_xy(kL, 1.5f, 1.5f)); // the notch
    EXPECT_FALSE(inside_xy(kL, -0.5f, 0.5f));
    EXPECT_FALSE(inside_xy(kL, 3.0f, 0.5f));
    // Rays through the reflex vertex (1, 1) and along the notch's edges at v = 1.
    EXPECT_TRUE(inside_xy(kL, 0.5f, 1.0f));
    EXPECT_FALSE(inside_xy(kL, 1.5f, 1.0f)); // on the notch's bottom edge, notch above it
    // The point's own coordinate along the projection axis is ignored.
    EXPECT_TRUE(contains_projected(kL, 2, Point3{0.5f, 0.5f, 100}));
}

TEST(Polygon, SelfIntersectingUsesEvenOdd) {
    // A pentagram: the central pentagon is covered twice, so even-odd leaves it out.
    std::vector<Point3> star;
    for (int i = 0; i < 5; ++i) {
        const double a = std::numbers::pi / 2 + i * 4 * std::numbers::pi / 5;
        star.push_back(Point3{float(std::cos(a)), float(std::sin(a)), 0});
    }
    EXPECT_FALSE(inside_xy(star, 0.0f, 0.0f));
    EXPECT_TRUE(inside_xy(star, 0.0f, 0.8f)); // inside the top spike
}

TEST(Polygon, HalfOpenBoundaryRule) {
    // Left and bottom edges are in, right and top edges out; of the corners only (0, 0).
    EXPECT_TRUE(inside_xy(kSquare, 0.0f, 0.5f));
    EXPECT_FALSE(inside_xy(kSquare, 1.0f, 0.5f));
    EXPECT_TRUE(inside_xy(kSquare, 0.5f, 0.0f));
    EXPECT_FALSE(inside_xy(kSquare, 0.5f, 1.0f));
    EXPECT_TRUE(inside_xy(kSquare, 0.0f, 0.0f));
    EXPECT_FALSE(inside_xy(kSquare, 1.0f, 0.0f));
    EXPECT_FALSE(inside_xy(kSquare, 1.0f, 1.0f));
    EXPECT_FALSE(inside_xy(kSquare, 0.0f, 1.0f));
}

TEST(Polygon, SharedEdgesAreClaimedExactlyOnce) {
    // A 4 x 4 grid of unit cells, each cut along a diagonal into two triangles (alternating
    // diagonal direction), with the two windings mixed. Every lattice point (step 1/8) strictly
    // inside the grid lies in exactly one triangle; on the outer boundary in at most one.
    std::vector<std::vector<Point3>> pieces;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const float x = float(i), y = float(j);
            const Point3 p00{x, y, 0}, p10{x + 1, y, 0}, p11{x + 1, y + 1, 0}, p01{x, y + 1, 0};
            if ((i + j) % 2 == 0) {
                pieces.push_back({p00, p10, p11});
                pieces.push_back({p00, p01, p11}); // clockwise
            } else {
                pieces.push_back({p10, p11, p01});
                pieces.push_back({p10, p00, p01}); // clockwise
            }
        }
    for (int a = 0; a <= 32; ++a)
        for (int b = 0; b <= 32; ++b) {
            const float x = float(a) / 8.0f, y = float(b) / 8.0f;
            int claims = 0;
            for (const auto& piece : pieces)
                claims += inside_xy(piece, x, y) ? 1 : 0;
            const bool interior = a > 0 && a < 32 && b > 0 && b < 32;
            if (interior)
                EXPECT_EQ(claims, 1) << x << "," << y;
            else
                EXPECT_LE(claims, 1) << x << "," << y;
        }
}

TEST(Polygon, RayHitsAndMisses) {
    const auto hit = intersect(kL, Ray::half_line(Point3{0.5f, 1.5f, 2}, Vec3{0, 0, -2}));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->t, 1.0f);
    EXPECT_EQ(hit->point, (Point3{0.5f, 1.5f, 0}));
    EXPECT_FALSE(intersect(kL, Ray::half_line(Point3{1.5f, 1.5f, 2}, Vec3{0, 0, -1}))); // notch
    // Oblique, from below (no culling).
    const auto oblique = intersect(kL, Ray::half_line(Point3{0, 0, -1}, Vec3{0.5f, 0.25f, 1}));
    ASSERT_TRUE(oblique);
    EXPECT_EQ(oblique->t, 1.0f);
    EXPECT_EQ(oblique->point, (Point3{0.5f, 0.25f, 0}));
    // Parallel: in the plane and above it.
    EXPECT_FALSE(intersect(kL, Ray::line(Point3{-1, 0.5f, 0}, Vec3{1, 0, 0})));
    EXPECT_FALSE(intersect(kL, Ray::line(Point3{-1, 0.5f, 1}, Vec3{1, 0, 0})));
    // Range limits.
    const Point3 above{0.5f, 0.5f, 1};
    EXPECT_FALSE(intersect(kL, Ray::half_line(above, Vec3{0, 0, 1})));
    EXPECT_EQ(intersect(kL, Ray::line(above, Vec3{0, 0, 1}))->t, -1.0f);
    EXPECT_FALSE(intersect(kL, Ray::segment(above, Point3{0.5f, 0.5f, 0.25f})));
    EXPECT_EQ(intersect(kL, Ray::segment(above, Point3{0.5f, 0.5f, 0}))->t, 1.0f);
    const Ray on = Ray::half_line(Point3{0.5f, 0.5f, 0}, Vec3{0, 1, 1});
    EXPECT_EQ(intersect(kL, on)->t, 0.0f);
    EXPECT_FALSE(intersect(kL, Ray{on.origin, on.direction, 1e-4f, kInfinity}));
    // Non-finite rays.
    EXPECT_FALSE(intersect(kL, Ray::half_line(Point3{kNaN, 0.5f, 1}, Vec3{0, 0, -1})));
    EXPECT_FALSE(intersect(kL, Ray::half_line(above, Vec3{0, 0, -kInfinity})));
    EXPECT_FALSE(intersect(kL, Ray{above, Vec3{0, 0, -1}, kNaN, kInfinity}));
}

// Random star-shaped (generally concave) polygons with 3..12 vertices in random planes, and
// rays aimed at random points around them (fixed seed). The reference is independent: the
// polygon's own 2-D frame (its generating coordinates, in double) and the winding number by
// summed angles, with the plane hit in double. Cases whose reference hit point lies within
// kBand * s of the boundary (s = eps (|O - C| + |t D| + |C| + 1) |D||N| / |D.N| + eps (|C| + 1):
// the rounding of the hit point and of the vertices, C the centre) are counted as near-edge
// and not compared. Elsewhere hit/miss must agree, t within kBound s / |D|, and the float hit
// point must lie within kBound * s of the reference plane.
TEST(Polygon, RandomizedAgainstAngleSumReference) {
    constexpr double kBound = 4.0, kBand = 4.0;
    std::mt19937 rng(1974);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), radius(0.3, 1.0), pos(0.0, 1.0);
    int hits = 0, agree = 0, near_edge = 0;
    double worst_t = 0.0, worst_plane = 0.0;
    constexpr int kCases = 20000;
    for (int i = 0; i < kCases; ++i) {
        // An orthonormal frame (e1, e2, n) in double, then float vertices.
        std::array<double, 3> n{unit(rng), unit(rng), unit(rng)};
        const double nl = std::hypot(n[0], n[1], n[2]);
        for (double& c : n)
            c /= nl;
        std::array<double, 3> e1 =
            std::fabs(n[0]) < 0.9 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0};
        const double proj = e1[0] * n[0] + e1[1] * n[1] + e1[2] * n[2];
        for (int a = 0; a < 3; ++a)
            e1[a] -= proj * n[a];
        const double el = std::hypot(e1[0], e1[1], e1[2]);
        for (double& c : e1)
            c /= el;
        const std::array<double, 3> e2{n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2],
                                       n[0] * e1[1] - n[1] * e1[0]};
        const std::array<double, 3> centre{10 * unit(rng), 10 * unit(rng), 10 * unit(rng)};

        const int count = 3 + int(pos(rng) * 10);
        std::vector<std::array<double, 2>> flat; // generating coordinates
        std::vector<Point3> poly;
        for (int v = 0; v < count; ++v) {
            const double a = 2 * std::numbers::pi * (v + 0.8 * pos(rng)) / count;
            const double r = radius(rng);
            flat.push_back({r * std::cos(a), r * std::sin(a)});
        }
        for (const auto& f : flat) {
            Point3 p;
            for (int a = 0; a < 3; ++a)
                p[a] = float(centre[a] + f[0] * e1[a] + f[1] * e2[a]);
            poly.push_back(p);
        }
        // The float vertices are the polygon; its reference plane is fitted to them in
        // double (Newell), so the reference does not inherit the float rounding of the input.
        std::array<double, 3> nd{0, 0, 0}, cd{0, 0, 0};
        for (int v = 0; v < count; ++v) {
            const Point3 a = poly[v], b = poly[(v + 1) % count];
            nd[0] += (double(a.y) - b.y) * (double(a.z) + b.z);
            nd[1] += (double(a.z) - b.z) * (double(a.x) + b.x);
            nd[2] += (double(a.x) - b.x) * (double(a.y) + b.y);
            for (int c = 0; c < 3; ++c)
                cd[c] += double(a[c]) / count;
        }
        const double ndl = std::hypot(nd[0], nd[1], nd[2]);

        const std::array<double, 2> target{0.9 * unit(rng), 0.9 * unit(rng)};
        Point3 origin, target3;
        for (int a = 0; a < 3; ++a) {
            target3[a] = float(centre[a] + target[0] * e1[a] + target[1] * e2[a]);
            origin[a] = target3[a] + float(3 * unit(rng));
        }
        const Ray ray = Ray::half_line(origin, target3 - origin);

        // Reference: plane hit in double, then the hit expressed in the generating frame.
        double dn = 0, num = 0;
        for (int a = 0; a < 3; ++a) {
            dn += nd[a] * ray.direction[a];
            num += nd[a] * (cd[a] - ray.origin[a]);
        }
        const double t_ref = num / dn;
        std::array<double, 2> q{0, 0};
        for (int a = 0; a < 3; ++a) {
            const double rel = ray.origin[a] + t_ref * ray.direction[a] - centre[a];
            q[0] += rel * e1[a];
            q[1] += rel * e2[a];
        }
        double winding = 0, edge_distance = std::numeric_limits<double>::infinity();
        for (int v = 0; v < count; ++v) {
            const auto& a = flat[v];
            const auto& b = flat[(v + 1) % count];
            winding += std::atan2((a[0] - q[0]) * (b[1] - q[1]) - (a[1] - q[1]) * (b[0] - q[0]),
                                  (a[0] - q[0]) * (b[0] - q[0]) + (a[1] - q[1]) * (b[1] - q[1]));
            const double ex = b[0] - a[0], ey = b[1] - a[1];
            const double s = std::clamp(
                ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
            edge_distance =
                std::min(edge_distance, std::hypot(q[0] - a[0] - s * ex, q[1] - a[1] - s * ey));
        }
        const bool ref_hit = t_ref >= 0 && std::fabs(winding) > std::numbers::pi;

        const double dlen = length(ray.direction);
        const double reach =
            std::hypot(ray.origin.x - cd[0], ray.origin.y - cd[1], ray.origin.z - cd[2]) +
            std::fabs(t_ref) * dlen;
        // The generating frame differs from the float vertices by their rounding, at the
        // scale of the coordinates.
        const double coords = std::hypot(centre[0], centre[1], centre[2]) + 1.0;
        const double s = kEps * (reach + coords) * dlen * ndl / std::fabs(dn) + kEps * coords;
        if (edge_distance <= kBand * s || std::fabs(t_ref) * dlen <= kBand * s) {
            ++near_edge;
            continue;
        }
        const auto got = intersect(poly, ray);
        ASSERT_EQ(got.has_value(), ref_hit) << i << " edge distance " << edge_distance;
        ++agree;
        if (!got) continue;
        ++hits;
        const double t_err = std::fabs(got->t - t_ref) * dlen / s;
        double plane_err = 0;
        for (int a = 0; a < 3; ++a)
            plane_err += nd[a] / ndl * (got->point[a] - cd[a]);
        plane_err = std::fabs(plane_err) / s;
        worst_t = std::max(worst_t, t_err);
        worst_plane = std::max(worst_plane, plane_err);
        EXPECT_LE(t_err, kBound) << i;
        EXPECT_LE(plane_err, kBound) << i;
        EXPECT_EQ(got->point, ray.at(got->t));
    }
    EXPECT_GT(hits, kCases / 4);
    EXPECT_LT(near_edge, kCases / 100);
    std::printf("polygon: %d agree (%d hits), %d near-edge excluded; worst t error %.3f s, "
                "worst plane distance %.3f s\n",
                agree, hits, near_edge, worst_t, worst_plane);
}

// Area of random star polygons in random planes against a double-precision Newell sum of the
// same float vertices: relative error within kBound * eps * n (the sums have n terms).
TEST(Polygon, RandomizedAreaAgainstDouble) {
    constexpr double kBound = 4.0;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), pos(0.0f, 1.0f);
    double worst = 0.0;
    for (int i = 0; i < 5000; ++i) {
        const Vec3 e1 = normalize(Vec3{unit(rng), unit(rng), unit(rng)});
        const Vec3 e2 = normalize(cross(e1, Vec3{unit(rng), unit(rng), unit(rng)}));
        const Point3 centre{100 * unit(rng), 100 * unit(rng), 100 * unit(rng)};
        const int count = 3 + int(pos(rng) * 20);
        std::vector<Point3> flat;
        for (int v = 0; v < count; ++v) {
            const float a = 2 * std::numbers::pi_v<float> * (v + 0.8f * pos(rng)) / count;
            const float r = 0.3f + pos(rng);
            flat.push_back(Point3{r * std::cos(a), r * std::sin(a), 0});
        }
        const std::vector<Point3> poly =
            placed(flat, centre, e1, normalize(cross(cross(e1, e2), e1)));
        std::array<double, 3> nd{0, 0, 0};
        for (int v = 0; v < count; ++v) {
            const Point3 a = poly[v], b = poly[(v + 1) % count];
            nd[0] += (double(a.y) - b.y) * (double(a.z) + b.z);
            nd[1] += (double(a.z) - b.z) * (double(a.x) + b.x);
            nd[2] += (double(a.x) - b.x) * (double(a.y) + b.y);
        }
        const double ref = 0.5 * std::hypot(nd[0], nd[1], nd[2]);
        const double rel_area = std::fabs(area(poly) - ref) / ref / (kEps * count);
        const double rel_newell =
            std::fabs(0.5 * length(newell_normal(poly)) - ref) / ref / (kEps * count);
        worst = std::max({worst, rel_area, rel_newell});
        EXPECT_LE(rel_area, kBound) << i;
        EXPECT_LE(rel_newell, kBound) << i;
    }
    std::printf("polygon area: worst relative error %.3f eps * n\n", worst);
}
