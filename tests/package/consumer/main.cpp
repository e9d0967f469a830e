// A program that uses only the installed package: builds a Scene, traces a packet with the
// traversal counters on, and runs one kernel from the ISA's kernel table.
#include <cstdio>
#include <vector>

#include <kdpack/kdpack.hpp>
#include <kdpack/kernels.hpp>

int main() {
    // Two triangles: a unit square at z = 0.
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
    const kdpack::Scene scene(positions, indices);

    kdpack::RayPacket<8> rays;
    kdpack::HitPacket<8> hits;
    kdpack::clear_hits(hits);
    for (int i = 0; i < 8; ++i) // lanes 0-6 above the square, lane 7 beside it
        kdpack::set_ray(
            rays, i, kdpack::Ray::half_line({i < 7 ? 0.1f + 0.1f * i : 1.5f, 0.5f, 1}, {0, 0, -1}));
    kdpack::TraversalStats stats;
    const int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
    scene.intersect(rays, hits, valid, {.stats = &stats});
    int hit_lanes = 0;
    for (int i = 0; i < 8; ++i)
        hit_lanes += hits.prim_id[i] != kdpack::kInvalidPrim && rays.tfar[i] == 1.0f ? 1 : 0;

    const kdpack::KernelTable<4>& kernels = kdpack::kernels<4>();
    const kdpack::Box3 box{{0, 0, -1}, {1, 1, 0}};
    kdpack::RayPacket<4> four;
    for (int i = 0; i < 4; ++i)
        kdpack::set_ray(four, i, kdpack::Ray::half_line({0.5f, 0.5f, 1}, {0, 0, -1}));
    kdpack::IntervalPacket<4> spans;
    const std::uint32_t entered = kernels.intersect_packet_box(four, 0xfu, box, spans);

    std::printf("isa=%s hits=%d rays=%llu steps=%llu box=%x\n",
                kdpack::isa_name(scene.isa()).data(), hit_lanes,
                static_cast<unsigned long long>(stats.rays),
                static_cast<unsigned long long>(stats.inner_steps + stats.leaves), entered);
    return hit_lanes == 7 && stats.rays == 8 && stats.leaves > 0 && entered == 0xfu ? 0 : 1;
}
