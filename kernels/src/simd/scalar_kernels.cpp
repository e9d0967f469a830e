#include "scalar_kernels.hpp"

#include "kdpack/slab.hpp"

namespace kdpack::simd::scalar {
namespace {

constexpr bool lane_on(std::uint32_t mask, int i) {
    return ((mask >> i) & 1u) != 0;
}

template <int W>
std::uint32_t intersect_packet_triangles(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits,
                                         std::uint32_t active,
                                         std::span<const PrecomputedTriangle> tris) {
    std::uint32_t updated = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        const Ray ray = ray_at(rays, i);
        Hit hit = hit_at(rays, hits, i);
        bool found = false;
        for (const PrecomputedTriangle& tri : tris)
            found |= intersect(tri, ray, hit);
        if (!found) continue;
        set_hit(rays, hits, i, hit);
        updated |= 1u << i;
    }
    return updated;
}

template <int W>
std::uint32_t occluded_packet_triangles(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                        std::span<const PrecomputedTriangle> tris) {
    std::uint32_t occluded = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        const Ray ray = ray_at(rays, i);
        for (const PrecomputedTriangle& tri : tris) {
            Hit unbounded;
            if (intersect(tri, ray, unbounded)) {
                occluded |= 1u << i;
                break;
            }
        }
    }
    return occluded;
}

// One ray against the real lanes of the blocks, in storage order.
template <int W>
bool intersect_ray_blocks(const Ray& ray, Hit& hit, std::span<const TriangleBlock<W>> blocks) {
    bool found = false;
    for (const TriangleBlock<W>& block : blocks)
        for (int i = 0; i < W; ++i)
            if (lane_on(block.valid_mask, i)) found |= intersect(block.lane(i), ray, hit);
    return found;
}

template <int W>
bool occluded_ray_blocks(const Ray& ray, std::span<const TriangleBlock<W>> blocks) {
    for (const TriangleBlock<W>& block : blocks)
        for (int i = 0; i < W; ++i) {
            Hit unbounded;
            if (lane_on(block.valid_mask, i) && intersect(block.lane(i), ray, unbounded))
                return true;
        }
    return false;
}

template <int W>
std::uint32_t intersect_packet_blocks(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits,
                                      std::uint32_t active,
                                      std::span<const TriangleBlock<W>> blocks) {
    std::uint32_t updated = 0;
    for (int i = 0; i < W; ++i) {
        if (!lane_on(active, i)) continue;
        Hit hit = hit_at(rays, hits, i);
        if (!intersect_ray_blocks<W>(ray_at(rays, i), hit, blocks)) continue;
        set_hit(rays, hits, i, hit);
        updated |= 1u << i;
    }
    return updated;
}

template <int W>
std::uint32_t occluded_packet_blocks(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                     std::span<const TriangleBlock<W>> blocks) {
    std::uint32_t occluded = 0;
    for (int i = 0; i < W; ++i)
        if (lane_on(active, i) && occluded_ray_blocks<W>(ray_at(rays, i), blocks))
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
const Kernels<W>& table() {
    static constexpr Kernels<W> kTable = {
        Isa::scalar,
        &intersect_packet_triangles<W>,
        &occluded_packet_triangles<W>,
        &intersect_ray_blocks<W>,
        &occluded_ray_blocks<W>,
        &intersect_packet_blocks<W>,
        &occluded_packet_blocks<W>,
        &intersect_packet_box<W>,
        &intersect_packet_sphere<W>,
    };
    return kTable;
}

template const Kernels<4>& table<4>();
template const Kernels<8>& table<8>();
template const Kernels<16>& table<16>();

} // namespace kdpack::simd::scalar
