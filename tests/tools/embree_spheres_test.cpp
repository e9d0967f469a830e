// Spheres agree with Embree's sphere points (RTC_GEOMETRY_TYPE_SPHERE_POINT): on a scene of
// two sphere sets and a triangle mesh, kdpack's single rays, streams and occlusion report what
// Embree's rtcIntersect1 / rtcOccluded1 report (geom_id, prim_id, t, the direction of Ng,
// u = v = 0), rays starting inside a sphere included. Embree computes the roots its own way,
// so t agrees to a tolerance, and a ray that grazes a sphere (its distance to the centre
// within 1e-4 of the radius) may be a hit on one side and a miss on the other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack_tools/embree_scene.hpp"

namespace kdpack::tools {
namespace {

std::vector<Sphere> random_spheres(std::size_t count, float r0, float r1, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Sphere> out;
    for (std::size_t i = 0; i < count; ++i)
        out.push_back({{unit(rng), unit(rng), unit(rng)}, r0 + (r1 - r0) * unit(rng)});
    return out;
}

/// Rays from inside the unit cube and from a sphere around it, towards random points in it.
std::vector<Ray> random_rays(std::size_t count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 target{unit(rng), unit(rng), unit(rng)};
        const Point3 origin = i % 2 == 0
                                  ? Point3{unit(rng), unit(rng), unit(rng)}
                                  : Point3{3.0f * unit(rng) - 1.0f, -2.0f, 3.0f * unit(rng) - 1.0f};
        rays.push_back(Ray::half_line(origin, target - origin));
    }
    return rays;
}

/// The distance of the ray's line from the sphere's centre relative to its radius, in double.
double relative_miss_distance(const Sphere& s, const Ray& ray) {
    const double f[3] = {double(ray.origin.x) - s.center.x, double(ray.origin.y) - s.center.y,
                         double(ray.origin.z) - s.center.z};
    const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    const double fd = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double off2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double o = f[a] - fd / dd * d[a];
        off2 += o * o;
    }
    return std::sqrt(off2) / s.radius;
}

struct SphereScene {
    std::vector<Sphere> small = random_spheres(400, 0.01f, 0.05f, 71);
    std::vector<Sphere> large = random_spheres(30, 0.05f, 0.2f, 72);
    std::vector<float> positions = {0, 0, 0.5f, 1, 0, 0.5f, 0, 1, 0.5f, 1, 1, 0.5f};
    std::vector<std::uint32_t> indices = {0, 1, 2, 1, 3, 2};
    std::vector<SceneGeometry> list() const {
        return {{MeshView{}, 0xffffffffu, small},
                {MeshView{positions, indices}},
                {MeshView{}, 0xffffffffu, large}};
    }
    const Sphere* sphere(const Hit& hit) const {
        if (!hit.valid() || hit.geom == 1) return nullptr;
        return &(hit.geom == 0 ? small : large)[hit.prim];
    }
    /// Whether the two answers differ only where a ray grazes a sphere one of them reports.
    bool grazing(const Hit& a, const Hit& b, const Ray& ray) const {
        for (const Hit* h : {&a, &b})
            if (const Sphere* s = sphere(*h))
                if (std::fabs(relative_miss_distance(*s, ray) - 1.0) < 1e-4) return true;
        return false;
    }
};

bool same_hit(const Hit& a, const Hit& b) {
    if (a.valid() != b.valid()) return false;
    if (!a.valid()) return true;
    const float tol = 1e-4f * (std::fabs(b.t) + 1e-2f);
    if (a.geom != b.geom || a.prim != b.prim || !(std::fabs(a.t - b.t) <= tol)) return false;
    const float na = length(a.Ng), nb = length(b.Ng);
    return na > 0.0f && nb > 0.0f && length(a.Ng / na - b.Ng / nb) <= 1e-3f &&
           (a.geom == 1 || (a.u == 0.0f && a.v == 0.0f && b.u == 0.0f && b.v == 0.0f));
}

TEST(EmbreeSpheres, SingleRaysStreamsAndOcclusionAgreeWithSpherePoints) {
    const SphereScene scene;
    const std::vector<SceneGeometry> list = scene.list();
    EmbreeDevice device;
    const EmbreeScene embree(device, list);
    const Scene ours(list);
    const std::vector<Ray> rays = random_rays(4000, 73);
    std::vector<Hit> stream(rays.size());
    ours.intersect(rays, stream);
    std::vector<std::uint8_t> occluded(rays.size());
    ours.occluded(rays, occluded);
    std::size_t sphere_hits = 0, grazing = 0, failures = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        Ray a = rays[i], b = rays[i];
        Hit mine, theirs;
        ours.intersect(a, mine);
        embree.intersect1(b, theirs);
        sphere_hits += scene.sphere(theirs) != nullptr;
        const bool agree = same_hit(mine, theirs) && same_hit(stream[i], theirs) &&
                           (occluded[i] != 0) == embree.occluded1(rays[i]) &&
                           ours.occluded(rays[i]) == embree.occluded1(rays[i]);
        if (agree) continue;
        if (scene.grazing(mine, theirs, rays[i])) {
            ++grazing;
            continue;
        }
        if (failures++ < 5)
            ADD_FAILURE() << "ray " << i << ": kdpack t=" << mine.t << " geom=" << mine.geom
                          << " prim=" << mine.prim << " Ng=(" << mine.Ng.x << "," << mine.Ng.y
                          << "," << mine.Ng.z << "); Embree t=" << theirs.t
                          << " geom=" << theirs.geom << " prim=" << theirs.prim << " Ng=("
                          << theirs.Ng.x << "," << theirs.Ng.y << "," << theirs.Ng.z << ")";
    }
    EXPECT_EQ(failures, 0u);
    EXPECT_GT(sphere_hits, rays.size() / 4);
    EXPECT_LE(grazing, rays.size() / 500);
}

} // namespace
} // namespace kdpack::tools
