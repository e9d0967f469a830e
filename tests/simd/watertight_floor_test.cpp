// The watertight test's hit distance on a huge triangle seen from close by (a ground plane
// under a small model, docs/robustness.md, "Watertight mode"): every kernel form of every ISA
// this CPU runs, and the scalar reference, against a double-precision reference. The
// distance must not depend on how far the triangle's vertices are from the hit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "equivalence_support.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/triangle_watertight.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

constexpr float kFloorY = -0.1f;
constexpr std::uint32_t kModel = 2; // the small triangle's prim; the floor's are 0 and 1

/// A square floor of half-size `half` at y = -0.1 (prims 0 and 1) and a small, nearly level
/// triangle above it, near the origin (prim 2).
std::vector<WatertightTriangle> floor_and_model(float half) {
    const Point3 a{-half, kFloorY, -half}, b{half, kFloorY, -half}, c{half, kFloorY, half},
        d{-half, kFloorY, half};
    return {make_watertight_triangle(a, c, b, 0), make_watertight_triangle(a, d, c, 1),
            make_watertight_triangle({-0.05f, 0.0f, -0.05f}, {0.06f, 0.005f, -0.04f},
                                     {0.0f, -0.005f, 0.06f}, kModel)};
}

using Vec3D = std::array<double, 3>;

Vec3D sub(Point3 p, Point3 q) {
    return {double{p.x} - q.x, double{p.y} - q.y, double{p.z} - q.z};
}
Vec3D cross(const Vec3D& a, const Vec3D& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3D& a, const Vec3D& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The closest hit in double precision: t, and whether it is on the small triangle (the
/// floor's two triangles share a diagonal and a plane, so either is right). `clear` is false
/// when the ray passes within 1e-6 (relative) of the small triangle's edges, where float and
/// double may choose differently.
struct Expected {
    double t = INFINITY;
    bool model = false, clear = true;
};

Expected expected_hit(std::span<const WatertightTriangle> tris, const Ray& ray) {
    const Vec3D dir{ray.direction.x, ray.direction.y, ray.direction.z};
    Expected e;
    for (const WatertightTriangle& tri : tris) {
        const Vec3D e1 = sub(tri.b, tri.a), e2 = sub(tri.c, tri.a), to = sub(ray.origin, tri.a);
        const Vec3D p = cross(dir, e2), q = cross(to, e1);
        const double det = dot(e1, p);
        const double u = dot(to, p) / det, v = dot(dir, q) / det;
        const double margin = std::min({u, v, 1.0 - u - v});
        if (tri.prim == kModel && std::fabs(margin) < 1e-6) e.clear = false;
        // The distance to the plane, whose normal and offset are exact for the floor.
        const Vec3D n = cross(e1, e2);
        const double t = -dot(n, to) / dot(n, dir);
        if (margin < 0.0 || t < 0.0 || t >= e.t) continue;
        e.t = t;
        e.model = tri.prim == kModel;
    }
    return e;
}

/// Rays from near the origin, above and in front of the small triangle (none grazing it):
/// every other one aimed at a point of the triangle, the others at points of the floor around
/// it.
std::vector<Ray> rays_near_origin(const WatertightTriangle& model) {
    std::mt19937 rng(2013);
    std::vector<Ray> rays;
    for (int i = 0; i < 4096; ++i) {
        const Point3 origin{uniform(rng, -0.05f, 0.05f), uniform(rng, 0.15f, 0.25f),
                            uniform(rng, 0.1f, 0.2f)};
        const float u = uniform(rng, 0.0f, 1.0f), v = uniform(rng, 0.0f, 1.0f - u);
        const Point3 on_model = model.a + u * (model.b - model.a) + v * (model.c - model.a);
        const Point3 on_floor{uniform(rng, -0.3f, 0.3f), kFloorY, uniform(rng, -0.3f, 0.3f)};
        rays.push_back(Ray::half_line(origin, (i % 2 == 0 ? on_model : on_floor) - origin));
    }
    return rays;
}

using Tracer = std::function<std::vector<Hit>(std::span<const Ray>)>;

/// Every ray's hit by `trace` against the double-precision reference: the same surface, and t
/// within a relative 1e-6 (a few float ulps).
void check(const std::string& form, std::span<const WatertightTriangle> tris,
           std::span<const Ray> rays, const Tracer& trace) {
    const std::vector<Hit> hits = trace(rays);
    double worst = 0.0;
    std::size_t wrong_prim = 0, on_model = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Expected e = expected_hit(tris, rays[i]);
        if (!e.clear) continue;
        ASSERT_TRUE(hits[i].valid() && e.t < INFINITY) << form << ", ray " << i;
        wrong_prim += (hits[i].prim == kModel) == e.model ? 0 : 1;
        on_model += e.model ? 1 : 0;
        worst = std::max(worst, std::fabs(double{hits[i].t} - e.t) / e.t);
    }
    EXPECT_EQ(wrong_prim, 0u) << form;
    EXPECT_LE(worst, 1e-6) << form << ": worst relative error of t";
    EXPECT_GT(on_model, rays.size() / 3) << form << ": too few rays hit the small triangle";
    EXPECT_LT(on_model, rays.size() * 2 / 3) << form << ": too few rays hit the floor";
}

std::vector<Hit> scalar_hits(std::span<const WatertightTriangle> tris, std::span<const Ray> rays) {
    std::vector<Hit> hits(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const WatertightRay w = prepare_watertight(rays[i]);
        for (const WatertightTriangle& tri : tris)
            intersect(tri, w, hits[i]);
    }
    return hits;
}

/// W rays at a time through a packet entry point `run(packet, hits, active)`.
template <int W, class Run>
std::vector<Hit> packet_hits(std::span<const Ray> rays, Run run) {
    std::vector<Hit> out(rays.size());
    for (std::size_t first = 0; first < rays.size(); first += W) {
        RayPacket<W> packet{};
        HitPacket<W> hits;
        clear_hits(hits);
        std::uint32_t active = 0;
        for (int i = 0; i < W && first + i < rays.size(); ++i) {
            set_ray(packet, i, rays[first + i]);
            active |= 1u << i;
        }
        run(packet, hits, active);
        for (int i = 0; i < W && first + i < rays.size(); ++i)
            out[first + i] = hit_at(packet, hits, i);
    }
    return out;
}

template <int W>
void check_kernels(const KernelTable<W>& k, const std::string& where,
                   std::span<const WatertightTriangle> tris, std::span<const Ray> rays) {
    WatertightBlockVector<W> blocks;
    append_watertight_blocks<W>(blocks, tris);
    const std::span<const WatertightBlock<W>> block_span = blocks;
    check(where + " packet x triangles", tris, rays, [&](std::span<const Ray> r) {
        return packet_hits<W>(r, [&](RayPacket<W>& p, HitPacket<W>& h, std::uint32_t active) {
            k.intersect_packet_watertight_triangles(p, h, active, tris);
        });
    });
    check(where + " packet x blocks", tris, rays, [&](std::span<const Ray> r) {
        return packet_hits<W>(r, [&](RayPacket<W>& p, HitPacket<W>& h, std::uint32_t active) {
            k.intersect_packet_watertight_blocks(p, h, active, block_span);
        });
    });
    check(where + " ray x blocks", tris, rays, [&](std::span<const Ray> r) {
        std::vector<Hit> hits(r.size());
        for (std::size_t i = 0; i < r.size(); ++i)
            k.intersect_ray_watertight_blocks(r[i], hits[i], block_span);
        return hits;
    });
}

} // namespace

TEST(WatertightFloor, HitDistanceOnAHugeFloorIsAccurateInEveryForm) {
    for (float half : {1e3f, 1e5f, 1e6f}) {
        const std::vector<WatertightTriangle> tris = floor_and_model(half);
        const std::vector<Ray> rays = rays_near_origin(tris[kModel]);
        const std::string where = "half-size " + std::to_string(half);
        check(where + " scalar reference", tris, rays,
              [&](std::span<const Ray> r) { return scalar_hits(tris, r); });
        for (Isa isa : supported_simd_isas()) {
            const std::string at = where + " " + std::string(isa_name(isa));
            if (isa == Isa::sse4) check_kernels<4>(kernels<4>(isa), at, tris, rays);
            if (isa == Isa::avx2) check_kernels<8>(kernels<8>(isa), at, tris, rays);
            if (isa == Isa::avx512) check_kernels<16>(kernels<16>(isa), at, tris, rays);
        }
    }
}
