// The watertight SIMD kernels (kdpack/simd/triangle_watertight_kernels.hpp) instantiated per
// ISA for the equivalence test, behind memory-packet function pointers like the library's own
// kernel table (kdpack/simd/kernels.hpp). No xsimd here: the per-ISA TUs
// (watertight_<isa>.cpp) instantiate watertight_kernels.hpp with their ISA's flags.
#pragma once

#include <cstdint>
#include <span>

#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/triangle_watertight.hpp"

namespace kdpack::test {

/// The prepared rays of a packet as memory rows (for comparing prepare_watertight).
template <int W>
struct PreparedRows {
    float sx[W], sy[W], sz[W], tmin[W], tmax[W];
    std::uint32_t kx[W], ky[W], kz[W];
};

template <int W>
struct WatertightTable {
    /// Closest hit of each active lane over `tris` in order; returns the lanes updated.
    std::uint32_t (*intersect_packet_triangles)(RayPacket<W>& rays, HitPacket<W>& hits,
                                                std::uint32_t active,
                                                std::span<const WatertightTriangle> tris);
    /// Active lanes hit by any of `tris` within [tnear, tfar].
    std::uint32_t (*occluded_packet_triangles)(const RayPacket<W>& rays, std::uint32_t active,
                                               std::span<const WatertightTriangle> tris);
    /// Closest hit of one ray over the blocks' real lanes.
    bool (*intersect_ray_blocks)(const Ray& ray, Hit& hit,
                                 std::span<const WatertightBlock<W>> blocks);
    /// Whether one ray hits any real lane of the blocks.
    bool (*occluded_ray_blocks)(const Ray& ray, std::span<const WatertightBlock<W>> blocks);
    /// Closest hit of each active lane over the blocks' real lanes, in storage order.
    std::uint32_t (*intersect_packet_blocks)(RayPacket<W>& rays, HitPacket<W>& hits,
                                             std::uint32_t active,
                                             std::span<const WatertightBlock<W>> blocks);
    /// Active lanes hit by any real lane of the blocks.
    std::uint32_t (*occluded_packet_blocks)(const RayPacket<W>& rays, std::uint32_t active,
                                            std::span<const WatertightBlock<W>> blocks);
    /// simd::prepare_watertight of every lane, stored as rows.
    void (*prepare)(const RayPacket<W>& rays, PreparedRows<W>& out);
};

const WatertightTable<4>& watertight_table_sse4();
const WatertightTable<8>& watertight_table_avx2();
const WatertightTable<16>& watertight_table_avx512();

} // namespace kdpack::test
