// Vectorization regression test, layer 1 (triangles): for every ISA this machine runs, each
// SIMD triangle kernel (packet x triangles, one ray x blocks, packet x blocks; closest and
// any hit) gives bit-identical results to the scalar reference
// kdpack::intersect(const PrecomputedTriangle&, const Ray&, Hit&) on >= 1,000,000 random and
// adversarial ray/triangle pairs per kernel and ISA.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "equivalence_support.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/triangle_accel.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

constexpr std::size_t kPairsPerScale = 300'000; // x 4 scales >= 1M pairs per kernel and ISA
constexpr int kTrianglesPerScene = 40;

struct Scene {
    std::vector<Point3> a, b, c;           // the vertices of every kept triangle
    std::vector<PrecomputedTriangle> tris; // their terms, prim = index
};

// Random triangles plus the awkward ones: slivers, axis-aligned (k ties), tiny-area and
// exact duplicates (ties in t: the earlier one must win in every kernel).
Scene make_scene(std::mt19937& rng, const Scale& s) {
    Scene scene;
    auto add = [&](Point3 a, Point3 b, Point3 c) {
        const auto t = precompute_triangle(a, b, c, static_cast<std::uint32_t>(scene.tris.size()));
        if (!t) return;
        scene.a.push_back(a);
        scene.b.push_back(b);
        scene.c.push_back(c);
        scene.tris.push_back(*t);
    };
    while (scene.tris.size() < kTrianglesPerScene) {
        const Point3 a = random_point(rng, s), b = random_point(rng, s), c = random_point(rng, s);
        switch (pick(rng, 6)) {
        case 0: // sliver: c almost on the segment ab
            add(a, b, lerp(a, b, uniform(rng, 0.0f, 1.0f)) + (c - a) * 1e-4f);
            break;
        case 1: { // axis-aligned: two equal normal components or a pure axis normal
            Point3 b2 = b, c2 = c;
            const int axis = pick(rng, 3);
            b2[axis] = a[axis];
            c2[axis] = a[axis];
            add(a, b2, c2);
            break;
        }
        case 2: // duplicate of the previous triangle with a new id
            if (!scene.tris.empty()) add(scene.a.back(), scene.b.back(), scene.c.back());
            break;
        default:
            add(a, b, c);
        }
    }
    return scene;
}

// The scalar t of `ray` against triangle j (NaN on a miss of the plane).
float plane_t(const Scene& scene, std::size_t j, const Ray& ray) {
    PrecomputedTriangle wide = scene.tris[j];
    // Same t arithmetic, but with the edge terms zeroed: beta = gamma = 0 always passes.
    wide.b_nu = wide.b_nv = wide.b_d = wide.c_nu = wide.c_nv = wide.c_d = 0.0f;
    Hit hit;
    Ray line = ray;
    line.tmin = -kInfinity;
    line.tmax = kInfinity;
    return intersect(wide, line, hit) ? hit.t : kNaN;
}

// A ray aimed at (or near, or along, or through the edges of) a random triangle, or a bad one.
Ray make_ray(std::mt19937& rng, const Scale& s, const Scene& scene) {
    const std::size_t j = static_cast<std::size_t>(pick(rng, static_cast<int>(scene.tris.size())));
    const Point3 a = scene.a[j], b = scene.b[j], c = scene.c[j];
    Point3 origin = random_point(rng, s, 3.0f);
    Point3 target = affine(a, b, c, uniform(rng, -0.2f, 1.2f), uniform(rng, -0.2f, 1.2f));
    Ray ray = Ray::half_line(origin, target - origin);
    switch (pick(rng, 14)) {
    case 0: // through a vertex
        ray.direction = (pick(rng, 3) == 0 ? a : (chance(rng, 0.5) ? b : c)) - origin;
        break;
    case 1: { // through an edge
        const float w = uniform(rng, 0.0f, 1.0f);
        const int e = pick(rng, 3);
        target = e == 0 ? lerp(a, b, w) : (e == 1 ? lerp(b, c, w) : lerp(c, a, w));
        ray.direction = target - origin;
        break;
    }
    case 2: { // grazing: almost in the plane
        const Vec3 n = cross(b - a, c - a);
        const Vec3 in_plane = (target - a) - n * (dot(target - a, n) / dot(n, n));
        ray.origin = target - in_plane * 2.0f + n * (1e-6f * length(in_plane) / length(n));
        ray.direction = in_plane + n * (-1e-6f * length(in_plane) / length(n));
        break;
    }
    case 3: // parallel to the plane (along an edge), from a point of the plane or off it
        ray.origin = chance(rng, 0.5) ? lerp(a, c, 0.5f) - (b - a) : origin;
        ray.direction = b - a;
        break;
    case 4: { // a NaN or infinite origin or direction component
        const float bad[] = {kNaN, kInfinity, -kInfinity};
        const float v = bad[pick(rng, 3)];
        (chance(rng, 0.5) ? ray.origin[pick(rng, 3)] : ray.direction[pick(rng, 3)]) = v;
        break;
    }
    case 5:
        ray.direction = {0.0f, 0.0f, 0.0f};
        break;
    case 6: { // window edges at the plane's exact t
        const float t = plane_t(scene, j, ray);
        switch (pick(rng, 5)) {
        case 0:
            ray.tmax = t;
            break;
        case 1:
            ray.tmin = t;
            break;
        case 2:
            ray.tmax = std::nextafter(t, -kInfinity);
            break;
        case 3:
            ray.tmin = std::nextafter(t, kInfinity);
            break;
        default:
            ray.tmin = ray.tmax = t;
        }
        break;
    }
    case 7: // NaN window
        (chance(rng, 0.5) ? ray.tmin : ray.tmax) = kNaN;
        break;
    case 8: // a line, hitting behind its origin as well
        ray.tmin = -kInfinity;
        ray.origin = target + (target - origin);
        break;
    case 9: // a segment ending before or after the triangle
        ray.tmax = uniform(rng, 0.5f, 1.5f);
        break;
    case 10: // a tiny direction (t becomes huge)
        ray.direction = ray.direction * 1e-30f;
        break;
    default:
        break;
    }
    return ray;
}

// Lane hit state before the call: none yet, or an earlier hit at a distance that may tie
// with a triangle's t exactly.
template <int W>
void init_lane(std::mt19937& rng, const Scene& scene, RayPacket<W>& rays, HitPacket<W>& hits, int i,
               const Ray& ray) {
    set_ray(rays, i, ray);
    rays.time[i] = 0.0f;
    rays.mask[i] = rays.id[i] = rays.flags[i] = 0;
    hits.Ng_x[i] = hits.Ng_y[i] = hits.Ng_z[i] = 0.0f;
    hits.u[i] = hits.v[i] = 0.0f;
    hits.prim_id[i] = hits.geom_id[i] = hits.inst_id[i] = kInvalidPrim;
    if (chance(rng, 0.2)) {
        const std::size_t j =
            static_cast<std::size_t>(pick(rng, static_cast<int>(scene.tris.size())));
        const float t = plane_t(scene, j, ray);
        if (std::isfinite(t) && t >= ray.tmin && t <= ray.tmax)
            set_hit(rays, hits, i, Hit{t, 0.25f, 0.25f, 1000u});
    }
}

template <int W>
void expect_same_lanes(const RayPacket<W>& got_rays, const HitPacket<W>& got_hits,
                       const RayPacket<W>& want_rays, const HitPacket<W>& want_hits,
                       const char* what, std::size_t& failures) {
    for (int i = 0; i < W; ++i) {
        const bool same = same_bits(got_rays.tfar[i], want_rays.tfar[i]) &&
                          same_bits(got_hits.u[i], want_hits.u[i]) &&
                          same_bits(got_hits.v[i], want_hits.v[i]) &&
                          got_hits.prim_id[i] == want_hits.prim_id[i] &&
                          got_hits.geom_id[i] == want_hits.geom_id[i] &&
                          got_hits.inst_id[i] == want_hits.inst_id[i];
        if (!same && failures++ < 10)
            ADD_FAILURE() << what << " lane " << i << ": t " << got_rays.tfar[i] << " vs "
                          << want_rays.tfar[i] << ", u " << got_hits.u[i] << " vs "
                          << want_hits.u[i] << ", v " << got_hits.v[i] << " vs " << want_hits.v[i]
                          << ", prim " << got_hits.prim_id[i] << " vs " << want_hits.prim_id[i]
                          << " (ray " << ray_at(want_rays, i).origin.x << ","
                          << ray_at(want_rays, i).origin.y << "," << ray_at(want_rays, i).origin.z
                          << " dir " << ray_at(want_rays, i).direction.x << ","
                          << ray_at(want_rays, i).direction.y << ","
                          << ray_at(want_rays, i).direction.z << ")";
    }
}

// Counts that make a pass meaningful: pairs tested, and lanes that hit and missed.
struct Coverage {
    std::size_t pairs = 0, hit_lanes = 0, miss_lanes = 0;
};

// The reference for one lane: the scalar test over triangles in order.
bool reference_closest(std::span<const PrecomputedTriangle> tris, const Ray& ray, Hit& hit) {
    bool found = false;
    for (const PrecomputedTriangle& tri : tris)
        found |= intersect(tri, ray, hit);
    return found;
}

bool reference_any(std::span<const PrecomputedTriangle> tris, const Ray& ray) {
    for (const PrecomputedTriangle& tri : tris) {
        Hit unbounded;
        if (intersect(tri, ray, unbounded)) return true;
    }
    return false;
}

template <int W>
void check_isa(Isa isa) {
    const KernelTable<W>& k = kernels<W>(isa);
    ASSERT_EQ(k.isa, isa);
    std::mt19937 rng(20261213u + static_cast<unsigned>(isa));
    Coverage packet_tris, ray_blocks, packet_blocks;
    std::size_t failures = 0;
    for (const Scale& s : kScales) {
        const Scene scene = make_scene(rng, s);
        // Blocks of mixed k with padding; the reference order is the blocks' lane order.
        TriangleBlockVector<W> blocks;
        append_blocks<W>(blocks, scene.tris);
        std::vector<PrecomputedTriangle> block_order;
        for (const TriangleBlock<W>& block : blocks)
            for (int i = 0; i < W; ++i)
                if ((block.valid_mask >> i) & 1u) block_order.push_back(block.lane(i));
        ASSERT_EQ(block_order.size(), scene.tris.size());

        const std::size_t packets = kPairsPerScale / (W * scene.tris.size()) + 1;
        for (std::size_t p = 0; p < packets; ++p) {
            alignas(64) RayPacket<W> rays;
            alignas(64) HitPacket<W> hits;
            for (int i = 0; i < W; ++i)
                init_lane(rng, scene, rays, hits, i, make_ray(rng, s, scene));
            const std::uint32_t active = random_active(rng, W);

            // Reference: lane by lane, scalar test in storage order.
            RayPacket<W> want_rays = rays, want_block_rays = rays;
            HitPacket<W> want_hits = hits, want_block_hits = hits;
            std::uint32_t want_updated = 0, want_block_updated = 0, want_occluded = 0;
            for (int i = 0; i < W; ++i) {
                if (!((active >> i) & 1u)) continue;
                const Ray ray = ray_at(rays, i);
                Hit hit = hit_at(rays, hits, i);
                if (reference_closest(scene.tris, ray, hit)) {
                    hit.geom = 0; // the bare kernels' geom_id (they know no geometries)
                    set_hit(want_rays, want_hits, i, hit);
                    want_updated |= 1u << i;
                }
                Hit block_hit = hit_at(rays, hits, i);
                if (reference_closest(block_order, ray, block_hit)) {
                    block_hit.geom = 0;
                    set_hit(want_block_rays, want_block_hits, i, block_hit);
                    want_block_updated |= 1u << i;
                }
                if (reference_any(scene.tris, ray)) want_occluded |= 1u << i;
                ++(want_updated >> i & 1u ? packet_tris.hit_lanes : packet_tris.miss_lanes);
            }

            // packet x triangles
            RayPacket<W> got_rays = rays;
            HitPacket<W> got_hits = hits;
            EXPECT_EQ(k.intersect_packet_triangles(got_rays, got_hits, active, scene.tris),
                      want_updated);
            expect_same_lanes(got_rays, got_hits, want_rays, want_hits, "packet x triangles",
                              failures);
            EXPECT_EQ(k.occluded_packet_triangles(rays, active, scene.tris), want_occluded);
            packet_tris.pairs += W * scene.tris.size();

            // packet x blocks
            got_rays = rays;
            got_hits = hits;
            EXPECT_EQ(k.intersect_packet_blocks(got_rays, got_hits, active, blocks),
                      want_block_updated);
            expect_same_lanes(got_rays, got_hits, want_block_rays, want_block_hits,
                              "packet x blocks", failures);
            EXPECT_EQ(k.occluded_packet_blocks(rays, active, blocks), want_occluded);
            packet_blocks.pairs += W * scene.tris.size();
            packet_blocks.hit_lanes +=
                static_cast<std::size_t>(__builtin_popcount(want_block_updated));

            // one ray x blocks, for every lane (active or not: each is a ray of its own)
            for (int i = 0; i < W; ++i) {
                const Ray ray = ray_at(rays, i);
                Hit want = hit_at(rays, hits, i), got = want;
                const bool want_found = reference_closest(block_order, ray, want);
                ASSERT_EQ(k.intersect_ray_blocks(ray, got, blocks), want_found);
                const bool same = same_bits(got.t, want.t) && same_bits(got.u, want.u) &&
                                  same_bits(got.v, want.v) && got.prim == want.prim;
                if (!same && failures++ < 10)
                    ADD_FAILURE() << "ray x blocks: t " << got.t << " vs " << want.t << ", prim "
                                  << got.prim << " vs " << want.prim;
                EXPECT_EQ(k.occluded_ray_blocks(ray, blocks), reference_any(block_order, ray));
                ++(want_found ? ray_blocks.hit_lanes : ray_blocks.miss_lanes);
                ray_blocks.pairs += scene.tris.size();
            }
        }
    }
    EXPECT_EQ(failures, 0u);
    for (const Coverage* c : {&packet_tris, &ray_blocks, &packet_blocks}) {
        EXPECT_GE(c->pairs, 1'000'000u);
        EXPECT_GT(c->hit_lanes, c->pairs / kTrianglesPerScene / 20); // >= 5% of lanes hit
    }
    EXPECT_GT(packet_tris.miss_lanes, packet_tris.pairs / kTrianglesPerScene / 20);
    std::printf("[ %-6s ] W=%d: %zu ray/triangle pairs per kernel; lanes hit/missed "
                "(packet x triangles) %zu/%zu\n",
                std::string(isa_name(isa)).c_str(), W, packet_tris.pairs, packet_tris.hit_lanes,
                packet_tris.miss_lanes);
}

void check(Isa isa) {
    switch (isa_width(isa)) {
    case 4:
        return check_isa<4>(isa);
    case 8:
        return check_isa<8>(isa);
    case 16:
        return check_isa<16>(isa);
    }
    FAIL() << "no kernels of width " << isa_width(isa);
}

} // namespace

// A machine that runs no SIMD ISA at all must not pass the vectorization suite silently.
TEST(TriangleEquivalence, SomeSimdIsaIsSupported) {
    ASSERT_FALSE(supported_simd_isas().empty())
        << "no SIMD ISA (sse4/avx2/avx512) is supported here: nothing vectorized is tested";
}

TEST(TriangleEquivalence, EverySupportedIsaMatchesTheScalarReference) {
    const std::vector<Isa> isas = supported_simd_isas();
    ASSERT_FALSE(isas.empty());
    for (Isa isa : isas) {
        SCOPED_TRACE(std::string(isa_name(isa)));
        check(isa);
    }
}

// The scalar table at every width is the reference loop itself (wiring and lane masks).
TEST(TriangleEquivalence, ScalarTableAtEveryWidth) {
    check_isa<4>(Isa::scalar);
    check_isa<8>(Isa::scalar);
    check_isa<16>(Isa::scalar);
}
