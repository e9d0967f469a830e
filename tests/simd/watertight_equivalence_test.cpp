// The watertight triangle test (Woop, Benthin & Wald 2013): the scalar reference against
// known answers and against the projection reference, then every SIMD shape against the
// scalar reference, bit for bit, for every ISA this CPU runs, on random and adversarial
// inputs (rays through shared edges and vertices, axis-parallel and tied directions, huge,
// tiny and far coordinates, degenerate triangles, NaN/Inf/zero lanes, partial masks).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "equivalence_support.hpp"
#include "isa_checks.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/triangle.hpp"
#include "kdpack/triangle_watertight.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

constexpr float kInf = kInfinity;

WatertightTriangle tri_of(Point3 a, Point3 b, Point3 c, std::uint32_t prim) {
    return make_watertight_triangle(a, b, c, prim);
}

bool hits_watertight(const WatertightTriangle& tri, const Ray& ray, Hit* out = nullptr) {
    Hit hit;
    const bool found = intersect(tri, prepare_watertight(ray), hit);
    if (out != nullptr) *out = hit;
    return found;
}

// --- the scalar reference ---------------------------------------------------------------

TEST(WatertightReference, HitsInteriorWithTheProjectionReferenceAnswer) {
    const WatertightTriangle tri = tri_of({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 7);
    const Ray ray = Ray::half_line({0.25f, 0.5f, 2.0f}, {0, 0, -1});
    Hit hit;
    ASSERT_TRUE(hits_watertight(tri, ray, &hit));
    EXPECT_EQ(hit.prim, 7u);
    EXPECT_FLOAT_EQ(hit.t, 2.0f);
    EXPECT_FLOAT_EQ(hit.u, 0.25f); // weight of b
    EXPECT_FLOAT_EQ(hit.v, 0.5f);  // weight of c
    const auto expected = kdpack::intersect(Triangle{tri.a, tri.b, tri.c}, ray);
    ASSERT_TRUE(expected);
    EXPECT_FLOAT_EQ(hit.t, expected->t);
}

TEST(WatertightReference, BothSidesAndEveryDominantAxisAndSign) {
    std::mt19937 rng(11);
    int agree = 0;
    for (int i = 0; i < 20000; ++i) {
        const Point3 a{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const Point3 b{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const Point3 c{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const float u = uniform(rng, 0.02f, 0.48f), v = uniform(rng, 0.02f, 0.48f);
        const Point3 target = affine(a, b, c, u, v);
        const Point3 origin{uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3)};
        const Ray ray = Ray::half_line(origin, target - origin);
        // Well-conditioned cases only (not thin, not grazing), where 1e-3 is a fair bound.
        const Vec3 n = cross(b - a, c - a);
        const float longest = std::max({dot(b - a, b - a), dot(c - a, c - a), dot(c - b, c - b)});
        const float cosine = std::fabs(dot(n, ray.direction)) /
                             std::sqrt(dot(n, n) * dot(ray.direction, ray.direction));
        if (std::sqrt(dot(n, n)) < 0.1f * longest || cosine < 0.2f) continue;
        const auto expected = kdpack::intersect(Triangle{a, b, c}, ray);
        Hit hit;
        const bool found = hits_watertight(tri_of(a, b, c, 0), ray, &hit);
        ASSERT_TRUE(expected) << "the projection reference missed, i = " << i;
        ASSERT_TRUE(found) << "interior point missed, i = " << i;
        EXPECT_NEAR(hit.t, 1.0f, 1e-3f);
        EXPECT_NEAR(hit.u, u, 1e-3f);
        EXPECT_NEAR(hit.v, v, 1e-3f);
        ++agree;
    }
    EXPECT_GT(agree, 5000);
}

TEST(WatertightReference, EdgesAndVerticesAreInclusive) {
    const WatertightTriangle tri = tri_of({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
    for (Point3 p : {Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0.5f, 0, 0},
                     Point3{0, 0.5f, 0}, Point3{0.5f, 0.5f, 0}})
        EXPECT_TRUE(hits_watertight(tri, Ray::half_line({p.x, p.y, 1.0f}, {0, 0, -1})))
            << p.x << " " << p.y;
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line({0.51f, 0.5f, 1.0f}, {0, 0, -1})));
}

TEST(WatertightReference, SharedEdgeOfTwoTrianglesIsNeverMissed) {
    // Two triangles sharing the edge p-q; rays through points of the edge from many origins.
    std::mt19937 rng(5);
    int missed = 0;
    for (int i = 0; i < 20000; ++i) {
        const Point3 p{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const Point3 q{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const Point3 r{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        const Point3 s = p + (q - p) * 0.5f + (p - r); // across the edge from r
        const Point3 on_edge = lerp(p, q, uniform(rng, 0, 1));
        const Point3 origin{uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -4, 4)};
        const Ray ray = Ray::half_line(origin, on_edge - origin);
        if (!hits_watertight(tri_of(p, q, r, 0), ray) && !hits_watertight(tri_of(q, p, s, 1), ray))
            ++missed;
    }
    EXPECT_EQ(missed, 0);
}

TEST(WatertightReference, BadInputsMiss) {
    const WatertightTriangle tri = tri_of({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
    const Point3 o{0.25f, 0.25f, 1.0f};
    const Vec3 down{0, 0, -1};
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line({kNaN, 0.25f, 1}, down)));
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line(o, {0, 0, kNaN})));
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line(o, {0, 0, -kInf})));
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line({kInf, 0.25f, 1}, down)));
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line(o, {0, 0, 0})));
    EXPECT_FALSE(hits_watertight(tri, Ray{o, down, 2.0f, 0.5f}));  // tmin > tmax
    EXPECT_FALSE(hits_watertight(tri, Ray{o, down, kNaN, kInf}));  // NaN window
    EXPECT_FALSE(hits_watertight(tri, Ray{o, down, 0.0f, 0.99f})); // before the plane
    EXPECT_FALSE(
        hits_watertight(tri_of({0, 0, kNaN}, {1, 0, 0}, {0, 1, 0}, 0), Ray::half_line(o, down)));
    EXPECT_FALSE(
        hits_watertight(tri_of({0, 0, 0}, {1, 1, 0}, {2, 2, 0}, 0), Ray::half_line(o, down)));
    EXPECT_FALSE(
        hits_watertight(tri_of({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0), Ray::half_line(o, down)));
    // A triangle left without its plane.
    EXPECT_FALSE(hits_watertight({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0}, Ray::half_line(o, down)));
    // A ray in the triangle's plane.
    EXPECT_FALSE(hits_watertight(tri, Ray::half_line({-1, 0.25f, 0}, {1, 0, 0})));
}

TEST(WatertightReference, HugeAndTinyCoordinatesHitFinitely) {
    for (float scale : {1e30f, 1e-30f, 1e-40f /* denormal */}) {
        const WatertightTriangle tri = tri_of({0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, 0);
        Hit hit;
        ASSERT_TRUE(hits_watertight(
            tri, Ray::half_line({0.25f * scale, 0.25f * scale, scale}, {0, 0, -1}), &hit))
            << scale;
        EXPECT_TRUE(std::isfinite(hit.t) && std::isfinite(hit.u) && std::isfinite(hit.v));
        EXPECT_NEAR(hit.u, 0.25f, 1e-3f);
    }
}

// --- random and adversarial inputs --------------------------------------------------------

// A random triangle at scale `s`, sometimes degenerate, non-finite or without a plane.
WatertightTriangle random_triangle(std::mt19937& rng, const Scale& s, std::uint32_t prim,
                                   bool adversarial) {
    WatertightTriangle t{random_point(rng, s), random_point(rng, s), random_point(rng, s), prim};
    if (adversarial) {
        switch (pick(rng, 12)) {
        case 0:
            t.b = t.a;
            break; // coincident vertices
        case 1:
            t.c = lerp(t.a, t.b, 0.5f);
            break; // collinear
        case 2:
            t.a.x = kNaN;
            break; // NaN vertex
        case 3:
            t.c.y = kInf;
            break; // Inf vertex
        case 4:
            t.c = t.a + (t.b - t.a) * 1e-7f + Vec3{0, 0, 1e-30f};
            break; // sliver
        case 5:
            return t; // no plane
        default:
            break;
        }
    }
    return tri_of(t.a, t.b, t.c, prim);
}

// A ray at scale `s` aimed at a triangle of `tris` (at an interior point, an edge point or a
// vertex), or random; with `adversarial`, sometimes axis-parallel, tied or untraceable.
Ray random_ray(std::mt19937& rng, const Scale& s, std::span<const WatertightTriangle> tris,
               bool adversarial) {
    Ray ray;
    ray.origin = random_point(rng, s, 3.0f);
    const WatertightTriangle& t = tris[pick(rng, static_cast<int>(tris.size()))];
    Point3 target = random_point(rng, s);
    switch (pick(rng, 4)) {
    case 0:
        target = affine(t.a, t.b, t.c, uniform(rng, 0, 0.5f), uniform(rng, 0, 0.5f));
        break;
    case 1:
        target = lerp(t.a, t.b, uniform(rng, 0, 1));
        break;
    case 2:
        target = pick(rng, 2) ? t.b : t.c;
        break;
    default:
        break;
    }
    ray.direction = target - ray.origin;
    if (adversarial) {
        switch (pick(rng, 16)) {
        case 0:
            ray.direction.x = 0.0f;
            break; // axis-parallel components
        case 1:
            ray.direction = {0.0f, -0.0f, ray.direction.z};
            break;
        case 2:
            ray.direction = {1.0f, -1.0f, 1.0f};
            break; // |D| ties between axes
        case 3:
            ray.direction = {-2.0f, 2.0f, 0.5f};
            break;
        case 4:
            ray.origin.y = kNaN;
            break;
        case 5:
            ray.direction.z = kInf;
            break;
        case 6:
            ray.direction = {0.0f, 0.0f, 0.0f};
            break;
        case 7:
            ray.tmin = 2.0f, ray.tmax = 1.0f;
            break; // empty window
        case 8:
            ray.tmin = kNaN;
            break;
        case 9:
            ray.direction = ray.direction * 1e-39f;
            break; // denormal direction
        case 10:
            ray = Ray::line(ray.origin, ray.direction);
            break;
        case 11:
            ray.tmax = uniform(rng, 0.0f, 1.0f);
            break; // window ends near the target
        default:
            break;
        }
    }
    return ray;
}

struct Inputs {
    std::vector<WatertightTriangle> tris;
    std::vector<Ray> rays;
};

Inputs make_inputs(std::uint32_t seed, const Scale& s, int triangles, int rays, bool adversarial) {
    std::mt19937 rng(seed);
    Inputs in;
    for (int i = 0; i < triangles; ++i)
        in.tris.push_back(random_triangle(rng, s, static_cast<std::uint32_t>(i), adversarial));
    if (adversarial) {
        // A closed octahedron: rays aimed at its shared edges and vertices take the exact path.
        const Point3 c = s.offset == 0.0f ? Point3{} : Point3{s.offset, s.offset, s.offset};
        const float r = s.size;
        const Point3 v[6] = {c + Vec3{r, 0, 0},  c + Vec3{-r, 0, 0}, c + Vec3{0, r, 0},
                             c + Vec3{0, -r, 0}, c + Vec3{0, 0, r},  c + Vec3{0, 0, -r}};
        const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
        for (const auto& face : f)
            in.tris.push_back(tri_of(v[face[0]], v[face[1]], v[face[2]],
                                     static_cast<std::uint32_t>(in.tris.size())));
    }
    for (int i = 0; i < rays; ++i)
        in.rays.push_back(random_ray(rng, s, in.tris, adversarial));
    return in;
}

// How many (ray, triangle) pairs of `in` take the double-precision path (a float edge
// function is 0 or not finite): the adversarial inputs must exercise it.
std::size_t exact_path_pairs(const Inputs& in) {
    std::size_t n = 0;
    for (const Ray& ray : in.rays) {
        const WatertightRay w = prepare_watertight(ray);
        for (const WatertightTriangle& t : in.tris) {
            const ShearedTriangle s = shear(t, w);
            const float e[3] = {s.cx * s.by - s.cy * s.bx, s.ax * s.cy - s.ay * s.cx,
                                s.bx * s.ay - s.by * s.ax};
            for (float x : e)
                if (x == 0.0f || !std::isfinite(x)) {
                    ++n;
                    break;
                }
        }
    }
    return n;
}

// --- comparison ---------------------------------------------------------------------------

template <int W>
std::string diff_packets(const RayPacket<W>& ra, const HitPacket<W>& ha, const RayPacket<W>& rb,
                         const HitPacket<W>& hb) {
    for (int i = 0; i < W; ++i) {
        if (!same_bits(ra.tfar[i], rb.tfar[i]) || !same_bits(ha.u[i], hb.u[i]) ||
            !same_bits(ha.v[i], hb.v[i]) || ha.prim_id[i] != hb.prim_id[i])
            return "lane " + std::to_string(i) + ": t " + std::to_string(ra.tfar[i]) + " vs " +
                   std::to_string(rb.tfar[i]) + ", prim " + std::to_string(ha.prim_id[i]) + " vs " +
                   std::to_string(hb.prim_id[i]);
    }
    return {};
}

bool same_hit(const Hit& a, const Hit& b) {
    return same_bits(a.t, b.t) && same_bits(a.u, b.u) && same_bits(a.v, b.v) && a.prim == b.prim;
}

template <int W>
struct Reference {
    static std::uint32_t intersect_packet(RayPacket<W>& rays, HitPacket<W>& hits,
                                          std::uint32_t active,
                                          std::span<const WatertightTriangle> tris) {
        std::uint32_t updated = 0;
        for (int i = 0; i < W; ++i) {
            if (!((active >> i) & 1u)) continue;
            const WatertightRay w = prepare_watertight(ray_at(rays, i));
            Hit hit = hit_at(rays, hits, i);
            bool found = false;
            for (const WatertightTriangle& t : tris)
                found = intersect(t, w, hit) || found;
            if (found) {
                set_hit(rays, hits, i, hit);
                updated |= 1u << i;
            }
        }
        return updated;
    }
    static std::uint32_t occluded_packet(const RayPacket<W>& rays, std::uint32_t active,
                                         std::span<const WatertightTriangle> tris) {
        std::uint32_t out = 0;
        for (int i = 0; i < W; ++i) {
            if (!((active >> i) & 1u)) continue;
            const WatertightRay w = prepare_watertight(ray_at(rays, i));
            for (const WatertightTriangle& t : tris) {
                Hit scratch;
                if (intersect(t, w, scratch)) {
                    out |= 1u << i;
                    break;
                }
            }
        }
        return out;
    }
};

template <int W>
std::vector<WatertightTriangle> block_lanes(std::span<const WatertightBlock<W>> blocks) {
    std::vector<WatertightTriangle> out;
    for (const auto& b : blocks)
        for (int i = 0; i < W; ++i)
            if ((b.valid_mask >> i) & 1u) out.push_back(b.lane(i));
    return out;
}

struct Counts {
    std::size_t pairs = 0, hits = 0;
};

template <int W>
void compare_on(const KernelTable<W>& simd, const Inputs& in, std::mt19937& rng,
                const std::string& where, Counts& counts) {
    WatertightBlockVector<W> blocks;
    append_watertight_blocks<W>(blocks, in.tris);
    const std::vector<WatertightTriangle> lanes = block_lanes<W>(blocks);
    const std::span<const WatertightTriangle> tris = in.tris;

    for (std::size_t first = 0; first + W <= in.rays.size(); first += W) {
        RayPacket<W> rays{};
        HitPacket<W> hits;
        clear_hits(hits);
        for (int i = 0; i < W; ++i)
            set_ray(rays, i, in.rays[first + i]);
        // Some lanes start with a hit already (prim valid, tfar = its t).
        for (int i = 0; i < W; ++i)
            if (chance(rng, 0.1)) set_hit(rays, hits, i, {uniform(rng, 0.5f, 2.0f), 0, 0, 99});
        const std::uint32_t active = random_active(rng, W);

        // prepare_watertight: the rows the kernels use, lane by lane (traceable lanes).
        PreparedRows<W> prep;
        prepare_watertight_rows<W>(rays, prep);
        for (int i = 0; i < W; ++i) {
            const WatertightRay w = prepare_watertight(ray_at(rays, i));
            ASSERT_TRUE(same_bits(prep.tmin[i], w.tmin) && same_bits(prep.tmax[i], w.tmax))
                << where << " prepare window, lane " << i;
            if (w.tmin > w.tmax) continue; // untraceable: only the empty window matters
            ASSERT_TRUE(prep.kx[i] == w.kx && prep.ky[i] == w.ky && prep.kz[i] == w.kz &&
                        same_bits(prep.sx[i], w.sx) && same_bits(prep.sy[i], w.sy) &&
                        same_bits(prep.sz[i], w.sz))
                << where << " prepare, lane " << i;
        }

        {
            RayPacket<W> r_ref = rays, r_simd = rays;
            HitPacket<W> h_ref = hits, h_simd = hits;
            const auto m_ref = Reference<W>::intersect_packet(r_ref, h_ref, active, tris);
            const auto m_simd =
                simd.intersect_packet_watertight_triangles(r_simd, h_simd, active, tris);
            ASSERT_EQ(m_ref, m_simd) << where << " packet x triangles mask";
            ASSERT_EQ(diff_packets(r_ref, h_ref, r_simd, h_simd), "")
                << where << " packet x triangles";
            counts.hits += static_cast<std::size_t>(std::popcount(m_ref));
        }
        ASSERT_EQ(Reference<W>::occluded_packet(rays, active, tris),
                  simd.occluded_packet_watertight_triangles(rays, active, tris))
            << where << " occluded packet x triangles";
        {
            RayPacket<W> r_ref = rays, r_simd = rays;
            HitPacket<W> h_ref = hits, h_simd = hits;
            const auto m_ref = Reference<W>::intersect_packet(r_ref, h_ref, active, lanes);
            const auto m_simd =
                simd.intersect_packet_watertight_blocks(r_simd, h_simd, active, blocks);
            ASSERT_EQ(m_ref, m_simd) << where << " packet x blocks mask";
            ASSERT_EQ(diff_packets(r_ref, h_ref, r_simd, h_simd), "")
                << where << " packet x blocks";
        }
        ASSERT_EQ(Reference<W>::occluded_packet(rays, active, lanes),
                  simd.occluded_packet_watertight_blocks(rays, active, blocks))
            << where << " occluded packet x blocks";

        for (int i = 0; i < W; ++i) {
            const Ray ray = ray_at(rays, i);
            const WatertightRay w = prepare_watertight(ray);
            Hit h_ref = hit_at(rays, hits, i), h_simd = h_ref;
            bool found_ref = false, occluded_ref = false;
            for (const WatertightTriangle& t : lanes) {
                found_ref = intersect(t, w, h_ref) || found_ref;
                Hit scratch;
                occluded_ref = occluded_ref || intersect(t, w, scratch);
            }
            const bool found_simd = simd.intersect_ray_watertight_blocks(ray, h_simd, blocks);
            ASSERT_EQ(found_ref, found_simd) << where << " ray x blocks, lane " << i;
            ASSERT_TRUE(same_hit(h_ref, h_simd)) << where << " ray x blocks hit, lane " << i;
            ASSERT_EQ(occluded_ref, simd.occluded_ray_watertight_blocks(ray, blocks))
                << where << " occluded ray x blocks, lane " << i;
        }
        counts.pairs += 3 * W * in.tris.size();
    }
}

template <int W>
void compare_isa(const KernelTable<W>& simd, Isa isa) {
    std::mt19937 rng(2013);
    Counts counts;
    std::size_t exact = 0;
    std::uint32_t seed = 1;
    for (const Scale& s : kScales) {
        for (bool adversarial : {false, true}) {
            const Inputs in = make_inputs(seed++, s, 48, adversarial ? 1024 : 2048, adversarial);
            if (adversarial) exact += exact_path_pairs(in);
            compare_on<W>(simd, in, rng,
                          std::string(isa_name(isa)) + " " + s.name +
                              (adversarial ? " adversarial" : " random"),
                          counts);
            if (::testing::Test::HasFatalFailure()) return;
        }
    }
    EXPECT_GE(counts.pairs, 1'000'000u);
    EXPECT_GT(counts.hits, counts.pairs / 3 / 48 / 10) << "too few hits to mean anything";
    EXPECT_GT(exact, 100u) << "the double-precision path was not exercised";
}

TEST(WatertightEquivalence, EverySupportedIsa) {
    const std::vector<Isa> isas = supported_simd_isas();
    ASSERT_FALSE(isas.empty()) << "no SIMD ISA is supported here: the kernels are untested";
    for (Isa isa : isas) {
        SCOPED_TRACE(isa_name(isa));
        if (isa == Isa::sse4) compare_isa<4>(kernels<4>(isa), isa);
        if (isa == Isa::avx2) compare_isa<8>(kernels<8>(isa), isa);
        if (isa == Isa::avx512) compare_isa<16>(kernels<16>(isa), isa);
    }
}

TEST(WatertightBlocks, SkipNonFiniteTrianglesAndPadWithLanesThatNeverHit) {
    std::vector<WatertightTriangle> tris;
    for (std::uint32_t i = 0; i < 6; ++i)
        tris.push_back(tri_of({0, 0, 0}, {i == 2 ? kNaN : 1.0f, 0, 0}, {0, 1, 0}, i));
    WatertightBlockVector<4> blocks;
    ASSERT_EQ(append_watertight_blocks<4>(blocks, tris), 2u);
    EXPECT_EQ(blocks[0].valid_mask, 0xfu);
    EXPECT_EQ(blocks[1].valid_mask, 0x1u);
    EXPECT_EQ(blocks[0].prim[2], 3u);
    EXPECT_EQ(blocks[1].prim[3], kInvalidPrim);
    // A ray through the padding lanes' location (all vertices at the origin) misses them.
    Hit hit;
    EXPECT_FALSE(
        intersect(blocks[1].lane(3), prepare_watertight(Ray::line({0, 0, 1}, {0, 0, -1})), hit));
}

TEST(WatertightBlocks, GroupLanesByTheirPlanesAxisWithTheirPlanes) {
    // Normals along z, x, y, z, x: planes of axis k = 2, 0, 1, 2, 0.
    const std::vector<WatertightTriangle> tris = {
        tri_of({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0), tri_of({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 1),
        tri_of({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 2), tri_of({0, 0, 2}, {1, 0, 2}, {0, 1, 2}, 3),
        tri_of({3, 0, 0}, {3, 1, 0}, {3, 0, 1}, 4)};
    WatertightBlockVector<4> blocks;
    ASSERT_EQ(append_watertight_blocks<4>(blocks, tris), 3u);
    const std::uint32_t k[3] = {0, 1, 2}, mask[3] = {0x3u, 0x1u, 0x3u};
    const std::uint32_t first[3][2] = {{1, 4}, {2, kInvalidPrim}, {0, 3}};
    for (int b = 0; b < 3; ++b) {
        EXPECT_EQ(blocks[b].k, k[b]) << b;
        EXPECT_EQ(blocks[b].valid_mask, mask[b]) << b;
        for (int i = 0; i < 2; ++i) {
            EXPECT_EQ(blocks[b].prim[i], first[b][i]) << b << " " << i;
            if (first[b][i] == kInvalidPrim) continue;
            const TrianglePlane& plane = tris[first[b][i]].plane;
            const TrianglePlane lane = blocks[b].lane(i).plane;
            EXPECT_TRUE(same_bits(lane.n_u, plane.n_u) && same_bits(lane.n_v, plane.n_v) &&
                        same_bits(lane.n_d, plane.n_d) && lane.k == plane.k)
                << b << " " << i;
        }
    }
}

} // namespace
