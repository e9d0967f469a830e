// Precomputed (Wald) triangle terms: the scalar reference against an independent double
// precision ray-triangle test, degenerate detection and counts, and k-uniform block packing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack/triangle.hpp"
#include "kdpack/triangle_accel.hpp"

using namespace kdpack;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Independent reference: barycentric coordinates of the line-plane point in double precision
// (Cramer's rule on O + tD = A + beta (B - A) + gamma (C - A)).
struct DoubleHit {
    bool valid = false;
    double t = 0, beta = 0, gamma = 0;
};

DoubleHit reference(Point3 a, Point3 b, Point3 c, const Ray& ray) {
    const double e1[3] = {double{b.x} - a.x, double{b.y} - a.y, double{b.z} - a.z};
    const double e2[3] = {double{c.x} - a.x, double{c.y} - a.y, double{c.z} - a.z};
    const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    const double s[3] = {double{ray.origin.x} - a.x, double{ray.origin.y} - a.y,
                         double{ray.origin.z} - a.z};
    auto det3 = [](const double* x, const double* y, const double* z) {
        return x[0] * (y[1] * z[2] - y[2] * z[1]) - y[0] * (x[1] * z[2] - x[2] * z[1]) +
               z[0] * (x[1] * y[2] - x[2] * y[1]);
    };
    const double md[3] = {-d[0], -d[1], -d[2]};
    const double det = det3(md, e1, e2);
    if (det == 0.0) return {};
    DoubleHit h;
    h.valid = true;
    h.t = det3(s, e1, e2) / det;
    h.beta = det3(md, s, e2) / det;
    h.gamma = det3(md, e1, s) / det;
    return h;
}

Point3 random_point(std::mt19937& rng, float extent) {
    std::uniform_real_distribution<float> u(-extent, extent);
    return {u(rng), u(rng), u(rng)};
}

PrecomputedTriangle precompute_or_fail(Point3 a, Point3 b, Point3 c, std::uint32_t prim) {
    const std::optional<PrecomputedTriangle> t = precompute_triangle(a, b, c, prim);
    EXPECT_TRUE(t.has_value());
    return t.value_or(PrecomputedTriangle{});
}

// Shape quality in (0, 1]: 1 for an equilateral triangle, -> 0 for slivers, whose barycentric
// coordinates are ill-conditioned in any float algorithm.
double quality(Point3 a, Point3 b, Point3 c) {
    const double area2 = length(cross(b - a, c - a));
    const double edges = length_squared(b - a) + length_squared(c - b) + length_squared(a - c);
    return 2.0 * std::sqrt(3.0) * area2 / edges;
}

} // namespace

// Random well-shaped triangles and rays aimed near them: wherever the double reference is
// clearly inside or clearly outside (margin 1e-3 in barycentric terms, far above float
// rounding for these shapes), the precomputed float test agrees, and its t, u, v match.
TEST(TriangleAccel, AgreesWithDoubleReferenceAwayFromEdges) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> w(-0.3f, 1.3f);
    int hits = 0, misses = 0;
    for (int i = 0; i < 200000; ++i) {
        const Point3 a = random_point(rng, 10.0f), b = random_point(rng, 10.0f),
                     c = random_point(rng, 10.0f);
        if (quality(a, b, c) < 0.2) continue;
        const std::optional<PrecomputedTriangle> tri = precompute_triangle(a, b, c, 7);
        ASSERT_TRUE(tri.has_value());
        const Point3 target = affine(a, b, c, w(rng), w(rng));
        const Point3 origin = random_point(rng, 20.0f);
        const Ray ray = Ray::half_line(origin, target - origin);
        const DoubleHit ref = reference(a, b, c, ray);
        ASSERT_TRUE(ref.valid);
        const double alpha = 1.0 - ref.beta - ref.gamma;
        const double margin = std::min({ref.beta, ref.gamma, alpha});
        Hit hit;
        const bool got = intersect(*tri, ray, hit);
        if (margin > 1e-3 && ref.t > 1e-3) {
            ++hits;
            ASSERT_TRUE(got) << "i=" << i;
            EXPECT_NEAR(hit.t, ref.t, 1e-3 * std::fabs(ref.t));
            EXPECT_NEAR(hit.u, ref.beta, 1e-3);
            EXPECT_NEAR(hit.v, ref.gamma, 1e-3);
            EXPECT_EQ(hit.prim, 7u);
        } else if (margin < -1e-3 || ref.t < -1e-3) {
            ++misses;
            ASSERT_FALSE(got) << "i=" << i;
            EXPECT_FALSE(hit.valid());
        }
    }
    EXPECT_GT(hits, 30000);
    EXPECT_GT(misses, 30000);
}

// u weighs vertex B and v vertex C: the hit point is affine(a, b, c, u, v).
TEST(TriangleAccel, BarycentricConvention) {
    const Point3 a{1, 2, 3}, b{4, 2, 3}, c{1, 6, 5};
    const PrecomputedTriangle tri = precompute_or_fail(a, b, c, 0);
    const Point3 target = affine(a, b, c, 0.25f, 0.5f);
    const Ray ray = Ray::half_line({0, 0, -10}, target - Point3{0, 0, -10});
    Hit hit;
    ASSERT_TRUE(intersect(tri, ray, hit));
    EXPECT_NEAR(hit.u, 0.25f, 1e-5f);
    EXPECT_NEAR(hit.v, 0.5f, 1e-5f);
    EXPECT_NEAR(hit.t, 1.0f, 1e-5f);
    const Point3 p = ray.at(hit.t), q = affine(a, b, c, hit.u, hit.v);
    EXPECT_NEAR(p.x, q.x, 1e-5f);
    EXPECT_NEAR(p.y, q.y, 1e-5f);
    EXPECT_NEAR(p.z, q.z, 1e-5f);
}

// With exactly representable terms, vertices and edges are hit (inclusive) and points a
// rounding step outside are not. (One ulp beyond the hypotenuse, 0.5 + next(0.5), rounds
// back to 1 in float: the test is inclusive on computed values, so two ulps are used.)
TEST(TriangleAccel, EdgesAndVerticesAreInclusive) {
    const PrecomputedTriangle tri = precompute_or_fail({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3);
    EXPECT_EQ(tri.k, 2u);
    const float out = std::nextafter(1.0f, 2.0f);
    struct Case {
        float x, y;
        bool hit;
    };
    const Case cases[] = {
        {0, 0, true},           {1, 0, true},
        {0, 1, true},           {0.5f, 0, true},
        {0, 0.5f, true},        {0.5f, 0.5f, true},
        {0.25f, 0.75f, true},   {out, 0, false},
        {0, out, false},        {-1e-30f, 0.5f, false},
        {0.5f, -1e-30f, false}, {0.5f, std::nextafter(std::nextafter(0.5f, 1.0f), 1.0f), false}};
    for (const Case& c : cases) {
        Hit hit;
        const Ray ray{{c.x, c.y, 1.0f}, {0, 0, -1}, 0.0f, kInfinity};
        EXPECT_EQ(intersect(tri, ray, hit), c.hit) << c.x << ", " << c.y;
        if (c.hit) {
            EXPECT_EQ(hit.t, 1.0f);
            EXPECT_EQ(hit.u, c.x);
            EXPECT_EQ(hit.v, c.y);
        }
    }
}

// The window is [tmin, tmax] inclusive; an existing hit is replaced only by a strictly
// closer one (ties keep the earlier primitive).
TEST(TriangleAccel, WindowAndClosestHitSemantics) {
    const PrecomputedTriangle tri = precompute_or_fail({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3);
    const Point3 o{0.25f, 0.25f, 2.0f};
    const Vec3 d{0, 0, -1};
    Hit hit;
    EXPECT_TRUE(intersect(tri, Ray{o, d, 2.0f, 2.0f}, hit));
    EXPECT_EQ(hit.t, 2.0f);
    hit = {};
    EXPECT_FALSE(intersect(tri, Ray{o, d, 0.0f, std::nextafter(2.0f, 0.0f)}, hit));
    EXPECT_FALSE(intersect(tri, Ray{o, d, std::nextafter(2.0f, 3.0f), kInfinity}, hit));
    EXPECT_FALSE(hit.valid());

    hit = {2.0f, 0.0f, 0.0f, 99u}; // an earlier primitive at the same distance
    EXPECT_FALSE(intersect(tri, Ray::half_line(o, d), hit));
    EXPECT_EQ(hit.prim, 99u);
    hit = {std::nextafter(2.0f, 3.0f), 0.0f, 0.0f, 99u};
    EXPECT_TRUE(intersect(tri, Ray::half_line(o, d), hit));
    EXPECT_EQ(hit.prim, 3u);

    // A line finds the triangle behind its origin; a half line does not.
    hit = {};
    EXPECT_FALSE(intersect(tri, Ray::half_line(o, {0, 0, 1}), hit));
    EXPECT_TRUE(intersect(tri, Ray::line(o, {0, 0, 1}), hit));
    EXPECT_EQ(hit.t, -2.0f);
}

// Parallel, in-plane, zero-direction and NaN/Inf rays are misses and never write NaN.
TEST(TriangleAccel, BadRaysMiss) {
    const PrecomputedTriangle tri = precompute_or_fail({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3);
    const Ray rays[] = {
        Ray::line({0.25f, 0.25f, 1.0f}, {1, 0, 0}), // parallel, off the plane
        Ray::line({0.25f, 0.25f, 0.0f}, {1, 0, 0}), // in the plane: 0/0
        Ray::line({0.25f, 0.25f, 1.0f}, {0, 0, 0}), // zero direction
        Ray::line({kNaN, 0.25f, 1.0f}, {0, 0, -1}),
        Ray::line({0.25f, 0.25f, 1.0f}, {0, kNaN, -1}),
        Ray::line({kInfinity, 0.25f, 1.0f}, {0, 0, -1}),
        Ray::line({0.25f, 0.25f, 1.0f}, {kInfinity, 0, -1}),
        Ray::half_line({0.25f, 0.25f, 1.0f}, {0, 0, -kInfinity}), // would give t = -1/inf = -0
        Ray::half_line({0.25f, 0.25f, 1.0f}, {0, 0, kInfinity}),
        Ray{{0.25f, 0.25f, 1.0f}, {0, 0, -1}, kNaN, kInfinity},
        Ray{{0.25f, 0.25f, 1.0f}, {0, 0, -1}, 0.0f, kNaN},
        Ray::line({0.25f, 0.25f, 1.0f}, {1e-45f, 0, 1e-45f}), // grazing: t ~ 1e45 overflows
    };
    for (const Ray& ray : rays) {
        Hit hit;
        EXPECT_FALSE(intersect(tri, ray, hit))
            << ray.origin.x << " " << ray.direction.x << " " << ray.tmin << " " << ray.tmax;
        EXPECT_FALSE(hit.valid());
        EXPECT_EQ(hit.t, kInfinity);
    }
}

TEST(TriangleAccel, ClassifiesDegenerateTriangles) {
    const Point3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0};
    EXPECT_EQ(classify_triangle(o, x, y), TriangleDefect::none);
    EXPECT_EQ(classify_triangle(o, x, {2, 0, 0}), TriangleDefect::zero_area); // collinear
    EXPECT_EQ(classify_triangle(o, o, y), TriangleDefect::zero_area);         // coincident
    EXPECT_EQ(classify_triangle(x, x, x), TriangleDefect::zero_area);         // a point
    EXPECT_EQ(classify_triangle(o, x, {0, 1e-45f, 0}),
              TriangleDefect::zero_area); // 1/area overflows
    EXPECT_EQ(classify_triangle({kNaN, 0, 0}, x, y), TriangleDefect::non_finite);
    EXPECT_EQ(classify_triangle(o, {0, kInfinity, 0}, y), TriangleDefect::non_finite);
    EXPECT_EQ(classify_triangle(o, x, {0, 0, -kInfinity}), TriangleDefect::non_finite);
    // Plane x + y + z = 9e38: every vertex is finite but n_d overflows float.
    EXPECT_EQ(classify_triangle({3e38f, 3e38f, 3e38f}, {3.3e38f, 2.7e38f, 3e38f},
                                {3e38f, 3.3e38f, 2.7e38f}),
              TriangleDefect::out_of_range);
    EXPECT_FALSE(precompute_triangle(o, x, {2, 0, 0}, 0).has_value());
    // Huge and tiny, but representable, triangles are kept.
    EXPECT_EQ(classify_triangle({1e30f, 0, 0}, {0, 1e30f, 0}, {0, 0, 1e30f}), TriangleDefect::none);
    EXPECT_EQ(classify_triangle({1e-30f, 0, 0}, {0, 1e-30f, 0}, {0, 0, 1e-30f}),
              TriangleDefect::none);
}

TEST(TriangleAccel, HugeAndTinyTrianglesAreHit) {
    for (float s : {1e-30f, 1e-10f, 1.0f, 1e10f, 1e30f}) {
        const Point3 a{s, 0, 0}, b{0, s, 0}, c{0, 0, s};
        const PrecomputedTriangle tri = precompute_or_fail(a, b, c, 1);
        const Point3 centre = affine(a, b, c, 1.0f / 3, 1.0f / 3);
        Hit hit;
        ASSERT_TRUE(intersect(tri, Ray::half_line({0, 0, 0}, to_vec(centre)), hit)) << s;
        EXPECT_NEAR(hit.t, 1.0f, 1e-5f);
        EXPECT_NEAR(hit.u, 1.0f / 3, 1e-5f);
        EXPECT_NEAR(hit.v, 1.0f / 3, 1e-5f);
    }
}

TEST(TriangleAccel, MeshPrecomputeReportsAndExcludesDefects) {
    const std::vector<float> positions = {
        0,    0, 0, 1,     0,     0,     0,       1,       0,     2,     0,       0,
        kNaN, 0, 0, 3e38f, 3e38f, 3e38f, 3.3e38f, 2.7e38f, 3e38f, 3e38f, 3.3e38f, 2.7e38f};
    const std::vector<std::uint32_t> indices = {0, 1, 2,  // ok
                                                0, 1, 3,  // collinear
                                                0, 4, 2,  // NaN vertex
                                                2, 1, 0,  // ok (other winding)
                                                1, 1, 1,  // point
                                                5, 6, 7}; // plane offset overflows float
    PrecomputeReport report;
    const std::vector<PrecomputedTriangle> tris = precompute_mesh({positions, indices}, &report);
    EXPECT_EQ(report.input, 6u);
    EXPECT_EQ(report.kept, 2u);
    EXPECT_EQ(report.zero_area, 2u);
    EXPECT_EQ(report.non_finite, 1u);
    EXPECT_EQ(report.out_of_range, 1u);
    ASSERT_EQ(tris.size(), 2u);
    EXPECT_EQ(tris[0].prim, 0u);
    EXPECT_EQ(tris[1].prim, 3u);

    const TriangleSoA soa = TriangleSoA::build({positions, indices});
    EXPECT_EQ(soa.size(), 2u);
    EXPECT_EQ(soa.report.zero_area, 2u);
    EXPECT_EQ(soa.at(1).prim, 3u);
    EXPECT_EQ(soa.at(1).b_d, tris[1].b_d);
    for (const auto* term : {&soa.n_u, &soa.n_v, &soa.n_d, &soa.b_nu, &soa.b_nv, &soa.b_d,
                             &soa.c_nu, &soa.c_nv, &soa.c_d})
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(term->data()) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(soa.prim.data()) % 64, 0u);
}

TEST(TriangleAccel, MeshErrorsAtTheBoundary) {
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<std::uint32_t> bad_index = {0, 1, 3};
    const std::vector<std::uint32_t> ragged = {0, 1};
    const std::vector<float> ragged_positions = {0, 0, 0, 1};
    auto code_of = [](const MeshView& mesh) {
        try {
            TriangleSoA::build(mesh);
        } catch (const Error& e) {
            return e.code();
        }
        return ErrorCode::io; // "no error" marker: never the expected code
    };
    EXPECT_EQ(code_of({positions, bad_index}), ErrorCode::invalid_mesh);
    EXPECT_EQ(code_of({positions, ragged}), ErrorCode::invalid_mesh);
    EXPECT_EQ(code_of({ragged_positions, std::vector<std::uint32_t>{}}), ErrorCode::invalid_mesh);
    EXPECT_EQ(TriangleSoA::build({positions, {}}).size(), 0u);
}

namespace {

// A triangle whose dominant normal axis is `k`, with id `prim`.
PrecomputedTriangle triangle_with_axis(std::uint32_t k, std::uint32_t prim) {
    Point3 a{0, 0, 0}, b{0, 0, 0}, c{0, 0, 0};
    b[static_cast<int>(next_axis(k))] = 1.0f;
    c[static_cast<int>(next_axis(next_axis(k)))] = 1.0f;
    a[static_cast<int>(k)] = 0.1f * static_cast<float>(prim);
    b[static_cast<int>(k)] = a[static_cast<int>(k)];
    c[static_cast<int>(k)] = a[static_cast<int>(k)];
    const PrecomputedTriangle t = precompute_or_fail(a, b, c, prim);
    EXPECT_EQ(t.k, k);
    return t;
}

template <int M>
void check_blocks() {
    // 2M + 1 triangles of k = 2, M - 1 of k = 0, none of k = 1, interleaved.
    std::vector<PrecomputedTriangle> tris;
    std::uint32_t prim = 0;
    for (int i = 0; i < 2 * M + 1; ++i) {
        tris.push_back(triangle_with_axis(2, prim++));
        if (i < M - 1) tris.push_back(triangle_with_axis(0, prim++));
    }
    TriangleBlockVector<M> blocks;
    blocks.emplace_back(); // appending keeps what is there
    const std::size_t appended = append_blocks<M>(blocks, tris);
    ASSERT_EQ(appended, 4u); // one block of k = 0, three of k = 2
    ASSERT_EQ(blocks.size(), 5u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(blocks.data()) % 64, 0u);
    const std::uint32_t full = (1u << M) - 1;
    EXPECT_EQ(blocks[1].k, 0u);
    EXPECT_EQ(blocks[1].valid_mask, full >> 1);
    EXPECT_EQ(blocks[2].k, 2u);
    EXPECT_EQ(blocks[2].valid_mask, full);
    EXPECT_EQ(blocks[3].valid_mask, full);
    EXPECT_EQ(blocks[4].k, 2u);
    EXPECT_EQ(blocks[4].valid_mask, 1u);
    EXPECT_EQ(blocks[4].count(), 1);

    // Order within a group is the input order, and every lane holds its triangle's terms.
    std::vector<PrecomputedTriangle> expected;
    for (std::uint32_t k : {0u, 2u})
        for (const PrecomputedTriangle& t : tris)
            if (t.k == k) expected.push_back(t);
    std::size_t next = 0;
    std::mt19937 rng(5);
    for (std::size_t b = 1; b < blocks.size(); ++b) {
        for (int lane = 0; lane < M; ++lane) {
            const PrecomputedTriangle got = blocks[b].lane(lane);
            if ((blocks[b].valid_mask >> lane) & 1u) {
                const PrecomputedTriangle& want = expected.at(next++);
                EXPECT_EQ(got.prim, want.prim);
                EXPECT_EQ(got.n_d, want.n_d);
                EXPECT_EQ(got.c_nv, want.c_nv);
                EXPECT_EQ(got.k, want.k);
                continue;
            }
            // Padding: never hits, whatever the ray (finite, through the origin, or a line).
            EXPECT_EQ(got.prim, kInvalidPrim);
            for (float v : {got.n_u, got.n_v, got.n_d, got.b_nu, got.b_nv, got.b_d, got.c_nu,
                            got.c_nv, got.c_d})
                EXPECT_FALSE(std::isnan(v));
            for (int r = 0; r < 1000; ++r) {
                Hit hit;
                const Ray ray = Ray::line(random_point(rng, r % 2 ? 1e-3f : 1e3f),
                                          to_vec(random_point(rng, 1.0f)));
                EXPECT_FALSE(intersect(got, ray, hit));
            }
        }
    }
    EXPECT_EQ(next, expected.size());
    EXPECT_EQ(append_blocks<M>(blocks, {}), 0u);
}

} // namespace

TEST(TriangleAccel, BlocksAreKUniformAndPadded4) {
    check_blocks<4>();
}
TEST(TriangleAccel, BlocksAreKUniformAndPadded8) {
    check_blocks<8>();
}
TEST(TriangleAccel, BlocksAreKUniformAndPadded16) {
    check_blocks<16>();
}

// The precomputed test and the scalar notes' algorithm (kdpack/triangle.hpp) agree on every
// random pair (well-shaped triangles, non-grazing rays) that is not within 1e-3 (barycentric)
// of an edge, with the same t, u, v convention.
TEST(TriangleAccel, AgreesWithTheNotesAlgorithm) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> w(-0.2f, 1.2f);
    int compared = 0, hits = 0;
    for (int i = 0; i < 200000; ++i) {
        const Point3 a = random_point(rng, 5.0f), b = random_point(rng, 5.0f),
                     c = random_point(rng, 5.0f);
        const std::optional<PrecomputedTriangle> tri = precompute_triangle(a, b, c, 1);
        if (!tri || quality(a, b, c) < 0.2) continue;
        const Point3 origin = random_point(rng, 20.0f);
        const Ray ray{origin, affine(a, b, c, w(rng), w(rng)) - origin, 0.0f, 1e30f};
        const DoubleHit ref = reference(a, b, c, ray);
        const double margin = std::min({ref.beta, ref.gamma, 1.0 - ref.beta - ref.gamma});
        if (std::fabs(margin) < 1e-3 || std::fabs(ref.t) < 1e-3) continue;
        // Grazing rays make t ill-conditioned in any algorithm; keep |cos| >= 0.05.
        const float cosine = dot(normalize(ray.direction), normalize(cross(b - a, c - a)));
        if (std::fabs(cosine) < 0.05f) continue;
        ++compared;
        const std::optional<TriangleHit> notes = kdpack::intersect(Triangle{a, b, c}, ray);
        Hit hit;
        ASSERT_EQ(intersect(*tri, ray, hit), notes.has_value()) << "i=" << i;
        if (!notes) continue;
        ++hits;
        EXPECT_NEAR(hit.t, notes->t, 1e-3f * std::fabs(notes->t));
        EXPECT_NEAR(hit.u, notes->u, 1e-3f);
        EXPECT_NEAR(hit.v, notes->v, 1e-3f);
    }
    EXPECT_GT(compared, 50000);
    EXPECT_GT(hits, 30000);
}
