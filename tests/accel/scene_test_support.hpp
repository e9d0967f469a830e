// Helpers shared by the Scene, packet and stream tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "kd_test_support.hpp"
#include "kdpack/error.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"
#include "scene_state.hpp"

namespace kdpack::test {

/// Runs `make` and returns the code (and message) of the kdpack::Error it throws; fails the
/// test if it throws none.
template <class Make>
ErrorCode error_code_of(Make&& make, std::string* message = nullptr) {
    try {
        make();
    } catch (const Error& e) {
        if (message) *message = e.what();
        return e.code();
    }
    ADD_FAILURE() << "expected kdpack::Error";
    return ErrorCode::invalid_argument;
}

/// Every ISA this CPU and OS run, scalar first.
inline std::vector<Isa> runnable_isas() {
    std::vector<Isa> isas;
    for (Isa isa : kAllIsas)
        if (isa_supported(isa)) isas.push_back(isa);
    return isas;
}

/// A scene forced to `isa`.
inline Scene scene_with_isa(const MeshView& mesh, Isa isa) {
    SceneOptions options;
    options.isa = isa;
    return Scene(mesh, options);
}

/// Whether `prim` is hit by `ray` at exactly t: a true tie with whatever prim was expected.
inline bool hits_at(const BruteForce& reference, std::uint32_t prim, const Ray& ray, float t) {
    const PrecomputedTriangle* tri = reference.find(prim);
    Hit hit;
    return tri != nullptr && intersect(*tri, ray, hit) && hit.t == t;
}

/// Whether `got` is the same closest hit as the single-ray `expected`: both misses, or the
/// same t bit for bit and the same (prim, u, v), or another prim hit at exactly that t.
inline bool same_closest_hit(const BruteForce& reference, const Ray& ray, const Hit& got,
                             const Hit& expected) {
    if (got.valid() != expected.valid()) return false;
    if (!got.valid()) return true;
    if (got.t != expected.t) return false;
    if (got.prim == expected.prim) return got.u == expected.u && got.v == expected.v;
    return hits_at(reference, got.prim, ray, got.t);
}

/// Pinhole camera rays in tiles of tile_w x tile_h pixels, tile by tile, so that consecutive
/// runs of tile_w * tile_h rays are the coherent packets a renderer would trace.
inline std::vector<Ray> camera_rays(Point3 eye, Point3 target, int tile_w, int tile_h, int tiles) {
    const Vec3 forward = normalize(target - eye);
    const Vec3 up_hint = std::fabs(forward.y) < 0.9f ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    const Vec3 right = normalize(cross(forward, up_hint));
    const Vec3 up = cross(right, forward);
    const int width = tile_w * tiles, height = tile_h * tiles;
    std::vector<Ray> rays;
    for (int ty = 0; ty < tiles; ++ty)
        for (int tx = 0; tx < tiles; ++tx)
            for (int y = ty * tile_h; y < (ty + 1) * tile_h; ++y)
                for (int x = tx * tile_w; x < (tx + 1) * tile_w; ++x) {
                    const float sx = (2.0f * (x + 0.5f) / width - 1.0f) * 0.6f;
                    const float sy = (2.0f * (y + 0.5f) / height - 1.0f) * 0.6f;
                    rays.push_back(Ray::half_line(eye, forward + sx * right + sy * up));
                }
    return rays;
}

/// Rays lying exactly in split planes of the scene's tree (zero direction along the split
/// axis, +0 and -0 in turn), `per_plane` consecutive rays in one plane. With per_plane > 1
/// they start near each other and point in nearly one direction, so that whole packets
/// share the plane; with 1 every ray has its own plane, origin and direction.
inline std::vector<Ray> split_plane_rays(const Scene& scene, std::size_t count, std::uint32_t seed,
                                         int per_plane) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::pair<int, float>> splits;
    for (const KdNode& node : kdpack::detail::scene_tree(scene).nodes())
        if (!node.is_leaf()) splits.emplace_back(node.axis(), node.split());
    std::vector<Ray> rays;
    if (splits.empty()) return rays;
    const Box3 box = scene.bounds();
    const Vec3 diag = box.diagonal();
    const auto in_box = [&] {
        return Vec3{diag.x * unit(rng), diag.y * unit(rng), diag.z * unit(rng)};
    };
    const bool grouped = per_plane > 1;
    while (rays.size() < count) {
        const auto [axis, split] = splits[rng() % splits.size()];
        const Point3 base = box.lo + in_box();
        const Vec3 d0 = random_direction(rng);
        for (int i = 0; i < per_plane && rays.size() < count; ++i) {
            Point3 origin = grouped ? base + 0.01f * in_box() : base;
            origin[axis] = split;
            Vec3 d = grouped ? d0 + 0.05f * random_direction(rng) : d0;
            d[axis] = rays.size() % 2 == 0 ? 0.0f : -0.0f;
            rays.push_back(Ray::half_line(origin, d));
        }
    }
    return rays;
}

/// Makes `ray` one of four bad rays every query must miss, without changing its direction's
/// octant unless it zeroes the direction: kind % 4 = 0 a NaN origin coordinate, 1 an infinite
/// one, 2 a zero direction, 3 an empty window (tmax < tmin).
inline void spoil(Ray& ray, std::size_t kind) {
    switch (kind % 4) {
    case 0:
        ray.origin.x = std::numeric_limits<float>::quiet_NaN();
        break;
    case 1:
        ray.origin.y = kInfinity;
        break;
    case 2:
        ray.direction = Vec3{};
        break;
    default:
        ray.tmax = ray.tmin - 1.0f;
        break;
    }
}

/// Fills every field of a packet pair with a recognisable pattern, so that any write to an
/// inactive lane is visible.
template <int W>
void poison(RayPacket<W>& rays, HitPacket<W>& hits, std::uint32_t seed) {
    std::mt19937 rng(seed);
    for (int i = 0; i < W; ++i) {
        set_ray(rays, i, Ray{{1.5f, -2.5f, 3.5f}, {0.25f, 0.5f, -1.0f}, 0.125f, 99.0f});
        rays.time[i] = 0.5f;
        rays.mask[i] = rays.id[i] = rays.flags[i] = rng();
        hits.Ng_x[i] = hits.Ng_y[i] = hits.Ng_z[i] = 7.0f;
        hits.u[i] = hits.v[i] = 0.75f;
        hits.prim_id[i] = hits.geom_id[i] = hits.inst_id[i] = 0xdeadbeefu + i;
    }
}

/// Whether lane i of two packet pairs is bit for bit the same in every field.
template <int W>
bool same_lane(const RayPacket<W>& ra, const HitPacket<W>& ha, const RayPacket<W>& rb,
               const HitPacket<W>& hb, int i) {
    const auto same = [i](const auto& x, const auto& y) {
        return std::memcmp(&x[i], &y[i], sizeof(x[i])) == 0;
    };
    return same(ra.org_x, rb.org_x) && same(ra.org_y, rb.org_y) && same(ra.org_z, rb.org_z) &&
           same(ra.tnear, rb.tnear) && same(ra.dir_x, rb.dir_x) && same(ra.dir_y, rb.dir_y) &&
           same(ra.dir_z, rb.dir_z) && same(ra.time, rb.time) && same(ra.tfar, rb.tfar) &&
           same(ra.mask, rb.mask) && same(ra.id, rb.id) && same(ra.flags, rb.flags) &&
           same(ha.Ng_x, hb.Ng_x) && same(ha.Ng_y, hb.Ng_y) && same(ha.Ng_z, hb.Ng_z) &&
           same(ha.u, hb.u) && same(ha.v, hb.v) && same(ha.prim_id, hb.prim_id) &&
           same(ha.geom_id, hb.geom_id) && same(ha.inst_id, hb.inst_id);
}

/// Which lanes of the checked packets are active: all, or a random two thirds.
enum class Masks { all, random };

/// Lanes checked, of them hits, and failures, of one packet or group check.
struct Tally {
    std::size_t lanes = 0, hits = 0, failures = 0;
};

} // namespace kdpack::test
