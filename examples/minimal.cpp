// The smallest complete kdpack program, and the code README.md shows: build a Scene from a
// few triangles, trace one 4-ray packet and one single ray, print the hits. It is compiled
// and run as a test (tests/examples), which checks the printed lines.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "kdpack/kdpack.hpp"

int main() {
    // A unit square at z = 0 (triangles 0 and 1) and a small triangle above it at z = 1 (2).
    // clang-format off
    const std::vector<float> positions = {0, 0, 0,  1, 0, 0,  1, 1, 0,  0, 1, 0,
                                          0.1f, 0.1f, 1,  0.5f, 0.1f, 1,  0.1f, 0.5f, 1};
    const std::vector<std::uint32_t> indices = {0, 1, 2,  0, 2, 3,  4, 5, 6};
    // clang-format on
    const kdpack::Scene scene(positions, indices); // throws kdpack::Error on a bad mesh

    // Four rays looking down from z = 2, in Embree's RTCRay4/RTCHit4 memory layout.
    const float xy[4][2] = {{0.2f, 0.2f}, {0.8f, 0.3f}, {0.3f, 0.8f}, {1.5f, 0.5f}};
    kdpack::RayPacket<4> rays;
    kdpack::HitPacket<4> hits;
    kdpack::clear_hits(hits); // prim_id = kInvalidPrim: "no hit yet"
    for (int i = 0; i < 4; ++i)
        kdpack::set_ray(rays, i, kdpack::Ray::half_line({xy[i][0], xy[i][1], 2}, {0, 0, -1}));
    const int valid[4] = {-1, -1, -1, -1}; // all lanes active, as Embree's valid masks
    scene.intersect(rays, hits, valid);
    for (int i = 0; i < 4; ++i) {
        if (hits.prim_id[i] == kdpack::kInvalidPrim)
            std::printf("packet lane %d: miss\n", i);
        else
            std::printf("packet lane %d: prim %u at t = %.3f\n", i, hits.prim_id[i], rays.tfar[i]);
    }

    // One ray from below the square, going up: it hits triangle 0 from behind at t = 1.
    kdpack::Ray ray = kdpack::Ray::half_line({0.7f, 0.2f, -1}, {0, 0, 1});
    kdpack::Hit hit;
    if (scene.intersect(ray, hit))
        std::printf("ray: prim %u at t = %.3f, u = %.3f, v = %.3f\n", hit.prim, hit.t, hit.u,
                    hit.v);
    std::printf("shadow ray blocked: %s\n",
                scene.occluded(kdpack::Ray::segment({0.2f, 0.2f, 2}, {0.2f, 0.2f, -1})) ? "yes"
                                                                                        : "no");
    return 0;
}
