// A scene of several geometries, as a renderer builds it: a triangle mesh (a floor) and a set
// of spheres, each with its geom_id (the order in the list) and a mask. Traces a packet and a
// single ray and prints, for each hit, which geometry and primitive it is and its geometric
// normal (Embree's convention: unnormalised; for a sphere, hit point - centre). It is compiled
// and run as a test (tests/examples), which checks the printed lines.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "kdpack/kdpack.hpp"

int main() {
    // geom_id 0: a floor, the square [-2, 2]^2 at z = 0 (two triangles).
    // clang-format off
    const std::vector<float> floor = {-2, -2, 0,  2, -2, 0,  2, 2, 0,  -2, 2, 0};
    const std::vector<std::uint32_t> floor_triangles = {0, 1, 2,  0, 2, 3};
    // clang-format on
    // geom_id 1: two spheres resting on it (centre, radius: Embree's sphere-point layout).
    const std::vector<kdpack::Sphere> balls = {{{-1, 0, 0.5f}, 0.5f}, {{1, 0, 1}, 1}};
    const kdpack::SceneGeometry geometries[] = {
        {.mesh = {floor, floor_triangles}},
        {.mesh = {}, .spheres = balls},
    };
    const kdpack::Scene scene(geometries); // throws kdpack::Error on a bad mesh or sphere

    // Four rays looking down from z = 3: onto sphere 0, sphere 1, the floor, past the floor.
    const float xy[4][2] = {{-1, 0}, {1, 0}, {0, 1}, {3, 0}};
    kdpack::RayPacket<4> rays;
    kdpack::HitPacket<4> hits;
    kdpack::clear_hits(hits);
    for (int i = 0; i < 4; ++i)
        kdpack::set_ray(rays, i, kdpack::Ray::half_line({xy[i][0], xy[i][1], 3}, {0, 0, -1}));
    const int valid[4] = {-1, -1, -1, -1};
    scene.intersect(rays, hits, valid);
    for (int i = 0; i < 4; ++i) {
        if (hits.geom_id[i] == kdpack::kInvalidPrim) {
            std::printf("lane %d: miss\n", i);
            continue;
        }
        std::printf("lane %d: geom %u prim %u at t = %.3f, Ng = (%.2f, %.2f, %.2f)\n", i,
                    hits.geom_id[i], hits.prim_id[i], rays.tfar[i], hits.Ng_x[i], hits.Ng_y[i],
                    hits.Ng_z[i]);
    }

    // A ray along the floor from the left hits sphere 0 on its side, where Ng points back
    // along -x.
    kdpack::Ray ray = kdpack::Ray::half_line({-3, 0, 0.5f}, {1, 0, 0});
    kdpack::Hit hit;
    if (scene.intersect(ray, hit))
        std::printf("ray: geom %u prim %u at t = %.3f, Ng = (%.2f, %.2f, %.2f)\n", hit.geom,
                    hit.prim, hit.t, hit.Ng.x, hit.Ng.y, hit.Ng.z);
    return 0;
}
