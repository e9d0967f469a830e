// The Isa::scalar row of every kernel table: each kernel as a loop over lanes calling the
// scalar references (triangle_accel.hpp, triangle_watertight.hpp, slab.hpp, sphere.hpp), the
// operations every SIMD entry point reproduces.
#include "kdpack/slab.hpp"
#include "simd/kernel_tables.hpp"

namespace kdpack::simd {
namespace {

constexpr bool lane_on(std::uint32_t mask, int i) {
    return ((mask >> i) & 1u) != 0;
}

// The projection test's and the watertight test's scalar reference on one ray: Tri is
// PrecomputedTriangle or WatertightTriangle, Block its block type.
bool test(const PrecomputedTriangle& tri, const Ray& ray, Hit& hit) {
    return intersect(tri, ray, hit);
}
bool test(const WatertightTriangle& tri, const Ray& ray, Hit& hit) {
    return intersect(tri, prepare_watertight(ray), hit);
}

/// Records a kernel's hit in lane i as the SIMD kernels do (store_hits): geom_id = 0, Ng
/// untouched (the bare kernels know no geometries and compute no normal).
template <int W>
void set_kernel_hit(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits, int i, Hit hit) {
    hit.geom = 0;
    hit.Ng = {hits.Ng_x[i], hits.Ng_y[i], hits.Ng_z[i]};
    set_hit(rays, hits, i, hit);
}

template <int W, class Tri>
std::uint32_t intersect_packet_triangles(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits,
                                         std::uint32_t active, std::span<const Tri> tris) {
    std::uint32_t updated = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        const Ray ray = ray_at(rays, i);
        Hit hit = hit_at(rays, hits, i);
        bool found = false;
        for (const Tri& tri : tris)
            found |= test(tri, ray, hit);
        if (!found) continue;
        set_kernel_hit(rays, hits, i, hit);
        updated |= 1u << i;
    }
    return updated;
}

template <int W, class Tri>
std::uint32_t occluded_packet_triangles(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                        std::span<const Tri> tris) {
    std::uint32_t occluded = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        const Ray ray = ray_at(rays, i);
        for (const Tri& tri : tris) {
            Hit unbounded;
            if (test(tri, ray, unbounded)) {
                occluded |= 1u << i;
                break;
            }
        }
    }
    return occluded;
}

// One ray against the real lanes of the blocks, in storage order.
template <class Block>
bool intersect_ray_blocks(const Ray& ray, Hit& hit, std::span<const Block> blocks) {
    bool found = false;
    for (const Block& block : blocks)
        for (int i = 0; i < Block::width; ++i)
            if (lane_on(block.valid_mask, i)) found |= test(block.lane(i), ray, hit);
    return found;
}

template <class Block>
bool occluded_ray_blocks(const Ray& ray, std::span<const Block> blocks) {
    for (const Block& block : blocks)
        for (int i = 0; i < Block::width; ++i) {
            Hit unbounded;
            if (lane_on(block.valid_mask, i) && test(block.lane(i), ray, unbounded)) return true;
        }
    return false;
}

template <int W, class Block>
std::uint32_t intersect_packet_blocks(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits,
                                      std::uint32_t active, std::span<const Block> blocks) {
    std::uint32_t updated = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        Hit hit = hit_at(rays, hits, i);
        if (!intersect_ray_blocks<Block>(ray_at(rays, i), hit, blocks)) continue;
        set_kernel_hit(rays, hits, i, hit);
        updated |= 1u << i;
    }
    return updated;
}

template <int W, class Block>
std::uint32_t occluded_packet_blocks(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                     std::span<const Block> blocks) {
    std::uint32_t occluded = 0;
    for (int i = 0; i < W; ++i)
        if (lane_on(active, i) && occluded_ray_blocks<Block>(ray_at(rays, i), blocks))
            occluded |= 1u << i;
    return occluded;
}

// Writes every lane's interval (Interval{} when inactive) and returns the non-empty lanes.
template <int W, class Primitive>
std::uint32_t intersect_packet_convex(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                      const Primitive& primitive, kdpack::IntervalPacket<W>& out) {
    std::uint32_t hit = 0;
    for (int i = 0; i < W; ++i) {
        const Interval range =
            lane_on(active, i) ? intersect(primitive, ray_at(rays, i)) : Interval{};
        out.enter[i] = range.enter;
        out.exit[i] = range.exit;
        if (!range.empty()) hit |= 1u << i;
    }
    return hit;
}

template <int W>
std::uint32_t intersect_packet_box(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                   const Box3& box, kdpack::IntervalPacket<W>& out) {
    return intersect_packet_convex<W>(rays, active, box, out);
}

template <int W>
std::uint32_t intersect_packet_sphere(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                      const Sphere& sphere, kdpack::IntervalPacket<W>& out) {
    return intersect_packet_convex<W>(rays, active, sphere, out);
}

} // namespace

template <int W>
const KernelTable<W>& scalar_kernel_table() {
    using Block = TriangleBlock<W>;
    using Tight = WatertightBlock<W>;
    static constexpr KernelTable<W> kTable = {
        Isa::scalar,
        &intersect_packet_triangles<W, PrecomputedTriangle>,
        &occluded_packet_triangles<W, PrecomputedTriangle>,
        &intersect_ray_blocks<Block>,
        &occluded_ray_blocks<Block>,
        &intersect_packet_blocks<W, Block>,
        &occluded_packet_blocks<W, Block>,
        &intersect_packet_triangles<W, WatertightTriangle>,
        &occluded_packet_triangles<W, WatertightTriangle>,
        &intersect_ray_blocks<Tight>,
        &occluded_ray_blocks<Tight>,
        &intersect_packet_blocks<W, Tight>,
        &occluded_packet_blocks<W, Tight>,
        &intersect_packet_box<W>,
        &intersect_packet_sphere<W>,
    };
    return kTable;
}

template const KernelTable<4>& scalar_kernel_table<4>();
template const KernelTable<8>& scalar_kernel_table<8>();
template const KernelTable<16>& scalar_kernel_table<16>();

} // namespace kdpack::simd
