// The watertightness gates of docs/robustness.md, shared by the default and the slow test:
//   gate 1  rays from random points inside a closed mesh, random directions;
//   gate 2  rays from inside aimed exactly at the mesh's vertices and at points of its edges;
//   gate 3  gates 1 and 2 on the mesh translated by 10^3, 10^5 and 10^6 (per axis).
// Every ray must hit. Escapes are counted for the projection test (brute force over Wald's
// precomputed triangles), for kdpack::Scene (kd-tree, single rays and streams) and for the
// watertight test (brute force over the scalar reference) and for the Scene in the watertight
// mode (SceneOptions::watertight, every query form on every ISA); both counts must be 0.
// The kd-tree must lose no hit of its own kernel: every ray for which brute force over the
// same triangles reports a hit on (within 2 ulps of the coordinates of) its triangle must hit
// through the Scene too. Hits the projection test reports far off their triangle (slivers,
// far offsets: thousands of ulps away) lie in cells the ray never crosses, so no spatial
// index finds them; they are counted ("off") and excluded from that rule.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "closed_meshes.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/triangle_watertight.hpp"
#include "scene_queries.hpp"
#include "vec3d.hpp"

namespace kdpack::test {

struct GateRays {
    std::vector<Ray> random; ///< gate 1
    std::vector<Ray> aimed;  ///< gate 2
};

struct Escapes {
    std::size_t rays = 0, projection = 0, scene = 0, stream = 0, watertight = 0;
    /// Rays the projection test hits only at points off the hit triangles (see above).
    std::size_t off = 0;
    /// Rays with an on-triangle projection hit that the Scene's single-ray / stream query
    /// misses: hits lost by the kd-tree.
    std::size_t lost = 0, stream_lost = 0;
    /// Escapes of the watertight Scene: the most of any ISA (query_every_form checks that
    /// every query form agrees with the single-ray one).
    std::size_t watertight_scene = 0;
};

/// Euclidean distance, in double, from p to the triangle (a, b, c): Ericson, "Real-Time
/// Collision Detection" (2005), 5.1.5, closest point by Voronoi regions.
inline double distance_to_triangle(Vec3d p, Point3 pa, Point3 pb, Point3 pc) {
    const Vec3d a = widen(pa), b = widen(pb), c = widen(pc);
    const Vec3d ab = b - a, ac = c - a, ap = p - a;
    const auto dist = [&](Vec3d q) { return std::sqrt(dot(p - q, p - q)); };
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return dist(a);
    const Vec3d bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return dist(b);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return dist(a + (d1 / (d1 - d3)) * ab);
    const Vec3d cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return dist(c);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return dist(a + (d2 / (d2 - d6)) * ac);
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return dist(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
    const double denom = 1.0 / (va + vb + vc);
    return dist(a + (vb * denom) * ab + (vc * denom) * ac);
}

inline Vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (;;) {
        const Vec3 d{n(rng), n(rng), n(rng)};
        if (dot(d, d) > 1e-6f) return d;
    }
}

/// Gate rays for `mesh` (centred at the origin, untranslated); `inside(rng)` draws a point
/// strictly inside it. At most `aimed` vertex and edge targets are used.
template <class Inside>
GateRays gate_rays(const ClosedMesh& mesh, Inside inside, std::size_t random, std::size_t aimed,
                   std::uint32_t seed) {
    std::mt19937 rng(seed);
    GateRays g;
    for (std::size_t i = 0; i < random; ++i)
        g.random.push_back(Ray::half_line(inside(rng), random_direction(rng)));
    const std::size_t tris = mesh.triangle_count();
    for (std::size_t i = 0; i < aimed; ++i) {
        const std::size_t tri = std::uniform_int_distribution<std::size_t>(0, tris - 1)(rng);
        const int corner = static_cast<int>(i % 3);
        const Point3 a = mesh.view().corner(tri, corner);
        const Point3 b = mesh.view().corner(tri, (corner + 1) % 3);
        // Alternately a vertex exactly, an edge point, and from the centre along the vertex.
        const Point3 origin = i % 4 == 3 ? Point3{} : inside(rng);
        const Point3 target =
            i % 2 == 0 ? a : lerp(a, b, std::uniform_real_distribution<float>(0, 1)(rng));
        g.aimed.push_back(Ray::half_line(origin, target - origin));
    }
    return g;
}

/// Escapes of `rays` (translated by `offset`) through the closed mesh `mesh` (translated).
inline Escapes count_escapes(const ClosedMesh& mesh, const std::vector<Ray>& rays) {
    const MeshView view = mesh.view();
    const std::vector<PrecomputedTriangle> projected = precompute_mesh(view, nullptr);
    std::vector<WatertightTriangle> watertight;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        watertight.push_back(make_watertight_triangle(view.corner(t, 0), view.corner(t, 1),
                                                      view.corner(t, 2),
                                                      static_cast<std::uint32_t>(t)));
    const Scene scene(view);
    std::vector<Hit> stream(rays.size());
    scene.intersect(rays, std::span<Hit>(stream));

    // "On its triangle": within 2 ulps of the magnitude of the coordinates involved (the
    // traversal band is 4, kd_tree.hpp).
    float scale = 0.0f;
    for (float x : mesh.positions)
        scale = std::max(scale, std::fabs(x));
    Escapes e;
    e.rays = rays.size();
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const Ray& ray = rays[r];
        const double tolerance =
            2.0 * std::numeric_limits<float>::epsilon() *
            (double{scale} +
             std::max({std::fabs(ray.origin.x), std::fabs(ray.origin.y), std::fabs(ray.origin.z)}));
        Hit brute;
        bool on_triangle = false;
        for (const PrecomputedTriangle& t : projected) {
            Hit h;
            if (!intersect(t, ray, h)) continue;
            if (h.t < brute.t) brute = h;
            const Vec3d at = widen(ray.origin) + double{h.t} * widen(ray.direction);
            on_triangle = on_triangle ||
                          distance_to_triangle(at, view.corner(t.prim, 0), view.corner(t.prim, 1),
                                               view.corner(t.prim, 2)) <= tolerance;
        }
        e.projection += brute.valid() ? 0 : 1;
        e.off += brute.valid() && !on_triangle ? 1 : 0;
        Ray traced = ray;
        Hit hit;
        const bool scene_hit = scene.intersect(traced, hit);
        e.scene += scene_hit ? 0 : 1;
        e.stream += stream[r].valid() ? 0 : 1;
        e.lost += on_triangle && !scene_hit ? 1 : 0;
        e.stream_lost += on_triangle && !stream[r].valid() ? 1 : 0;
        const WatertightRay w = prepare_watertight(ray);
        Hit wt;
        bool found = false;
        for (const WatertightTriangle& t : watertight)
            found = intersect(t, w, wt) || found;
        e.watertight += found ? 0 : 1;
    }

    SceneOptions tight;
    tight.watertight = true;
    for (Isa isa : every_isa()) {
        const Scene watertight_scene = scene_for(view, isa, tight);
        const std::vector<QueryResult> results = query_every_form(
            watertight_scene, rays, mesh.name + " watertight, " + std::string(isa_name(isa)));
        const auto escapes = static_cast<std::size_t>(std::count_if(
            results.begin(), results.end(), [](const QueryResult& q) { return !q.hit; }));
        e.watertight_scene = std::max(e.watertight_scene, escapes);
    }
    return e;
}

inline std::vector<Ray> translated(const std::vector<Ray>& rays, Vec3 offset) {
    std::vector<Ray> out = rays;
    for (Ray& r : out) {
        const Point3 target = r.origin + r.direction; // a point on the original ray
        r.origin = r.origin + offset;
        // Keep gate-2 rays aimed at the (rounded) translated target.
        r.direction = (target + offset) - r.origin;
    }
    return out;
}

/// Runs gates 1-3 on `mesh` and checks the watertight and no-lost-hit rules; prints one line
/// per gate and offset (the measurements of docs/robustness.md).
template <class Inside>
void run_gates(const ClosedMesh& mesh, Inside inside, std::size_t random, std::size_t aimed,
               std::initializer_list<float> offsets = {0.0f, 1e3f, 1e5f, 1e6f}) {
    const GateRays rays = gate_rays(mesh, inside, random, aimed, 7);
    for (float offset : offsets) {
        const Vec3 o{offset, offset, offset};
        const ClosedMesh moved = offset == 0.0f ? mesh : mesh.translated(o);
        for (int gate : {1, 2}) {
            const std::vector<Ray>& base = gate == 1 ? rays.random : rays.aimed;
            // Gate-2 rays are re-aimed at the translated vertices themselves.
            std::vector<Ray> traced = offset == 0.0f ? base : translated(base, o);
            if (gate == 2 && offset != 0.0f) {
                const GateRays again = gate_rays(
                    moved, [&](std::mt19937& rng) { return inside(rng) + o; }, 0, aimed, 7);
                traced = again.aimed;
                for (std::size_t i = 3; i < traced.size(); i += 4) { // "from the centre" rays
                    const Point3 target = traced[i].origin + traced[i].direction;
                    traced[i] = Ray::half_line(to_point(o), target - to_point(o));
                }
            }
            const Escapes e = count_escapes(moved, traced);
            std::printf("gate %d %-18s offset %-7g rays %6zu  escapes: projection %5zu (off %zu)  "
                        "scene %5zu  stream %5zu  watertight %zu (scene %zu)\n",
                        gate, mesh.name.c_str(), offset, e.rays, e.projection, e.off, e.scene,
                        e.stream, e.watertight, e.watertight_scene);
            const std::string where =
                mesh.name + " gate " + std::to_string(gate) + " offset " + std::to_string(offset);
            EXPECT_EQ(e.watertight, 0u) << where;
            EXPECT_EQ(e.watertight_scene, 0u) << where << ": watertight Scene";
            EXPECT_EQ(e.lost, 0u) << where << ": hits lost by the kd-tree (single rays)";
            EXPECT_EQ(e.stream_lost, 0u) << where << ": hits lost by the kd-tree (streams)";
        }
    }
}

/// A point strictly inside the unit icosphere (any subdivision): within the level-0 inradius.
inline Point3 inside_icosphere(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (;;) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        if (dot(p, p) < 0.7f * 0.7f) return to_point(p);
    }
}

} // namespace kdpack::test
