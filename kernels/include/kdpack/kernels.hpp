// The compiled SIMD kernels as a table per ISA and width: the entry points a benchmark or a
// compiler's vectorization check calls (docs/vectorization.md). No xsimd here: this header
// is safe in any translation unit.
//
// Every hot kernel is compiled once per ISA from one source (kernels/src/simd/isa_kernels.hpp,
// instantiated by cmake/KdpackIsa.cmake with that ISA's flags) and reached through
// kernels<W>(isa), which checks that the CPU runs the ISA; the scalar references (a loop over
// lanes calling triangle_accel.hpp, triangle_watertight.hpp, slab.hpp, sphere.hpp) are the
// table of Isa::scalar at every width. The SIMD entry points reproduce their scalar rows bit
// for bit (docs/numerics.md, "SIMD vs scalar tolerances"); tests/simd checks it per ISA.
//
// Lane masks are bitmasks: bit i stands for lane i of the packet. Closest-hit entry points
// return the lanes whose hit they updated, and record hits the Embree way
// (kdpack/packet.hpp); any-hit entry points return the lanes found occluded.
#pragma once

#include <cstdint>
#include <span>

#include "kdpack/box.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/triangle_watertight.hpp"

namespace kdpack {

/// The kernels for W-wide packets and blocks of one ISA, as function pointers.
template <int W>
struct KernelTable {
    Isa isa;

    // Wald's precomputed projection test (triangle_accel.hpp).

    /// Closest hit of each active lane over `tris` in order (t < current hit, ties keep the
    /// earlier).
    std::uint32_t (*intersect_packet_triangles)(RayPacket<W>& rays, HitPacket<W>& hits,
                                                std::uint32_t active,
                                                std::span<const PrecomputedTriangle> tris);
    /// Active lanes hit by any of `tris` within [tnear, tfar].
    std::uint32_t (*occluded_packet_triangles)(const RayPacket<W>& rays, std::uint32_t active,
                                               std::span<const PrecomputedTriangle> tris);
    /// Closest hit of one ray over the blocks' real lanes (scalar rule: tmin <= t <= tmax,
    /// t < hit.t); true iff `hit` was updated.
    bool (*intersect_ray_blocks)(const Ray& ray, Hit& hit,
                                 std::span<const TriangleBlock<W>> blocks);
    /// Whether one ray hits any real lane of the blocks within [tmin, tmax].
    bool (*occluded_ray_blocks)(const Ray& ray, std::span<const TriangleBlock<W>> blocks);
    /// Closest hit of each active lane over the blocks' real lanes, in storage order.
    std::uint32_t (*intersect_packet_blocks)(RayPacket<W>& rays, HitPacket<W>& hits,
                                             std::uint32_t active,
                                             std::span<const TriangleBlock<W>> blocks);
    /// Active lanes hit by any real lane of the blocks within [tnear, tfar].
    std::uint32_t (*occluded_packet_blocks)(const RayPacket<W>& rays, std::uint32_t active,
                                            std::span<const TriangleBlock<W>> blocks);

    // The watertight test (Woop, Benthin & Wald 2013; triangle_watertight.hpp), same shapes.

    std::uint32_t (*intersect_packet_watertight_triangles)(
        RayPacket<W>& rays, HitPacket<W>& hits, std::uint32_t active,
        std::span<const WatertightTriangle> tris);
    std::uint32_t (*occluded_packet_watertight_triangles)(const RayPacket<W>& rays,
                                                          std::uint32_t active,
                                                          std::span<const WatertightTriangle> tris);
    bool (*intersect_ray_watertight_blocks)(const Ray& ray, Hit& hit,
                                            std::span<const WatertightBlock<W>> blocks);
    bool (*occluded_ray_watertight_blocks)(const Ray& ray,
                                           std::span<const WatertightBlock<W>> blocks);
    std::uint32_t (*intersect_packet_watertight_blocks)(RayPacket<W>& rays, HitPacket<W>& hits,
                                                        std::uint32_t active,
                                                        std::span<const WatertightBlock<W>> blocks);
    std::uint32_t (*occluded_packet_watertight_blocks)(const RayPacket<W>& rays,
                                                       std::uint32_t active,
                                                       std::span<const WatertightBlock<W>> blocks);

    // Convex primitives: an entry/exit interval per lane.

    /// kdpack::intersect(box, ray) per active lane; returns the non-empty lanes. `out` gets
    /// every lane's interval (Interval{} for empty or inactive lanes).
    std::uint32_t (*intersect_packet_box)(const RayPacket<W>& rays, std::uint32_t active,
                                          const Box3& box, IntervalPacket<W>& out);
    /// kdpack::intersect(sphere, ray) per active lane; same conventions as the box.
    std::uint32_t (*intersect_packet_sphere)(const RayPacket<W>& rays, std::uint32_t active,
                                             const Sphere& sphere, IntervalPacket<W>& out);
};

/// The W-wide kernels of `isa`: the scalar references for Isa::scalar, which exist for every
/// W; otherwise `isa` must be the ISA of width W (sse4: 4, avx2: 8, avx512: 16). Throws
/// kdpack::Error: unsupported_isa if this CPU/OS cannot run `isa`, invalid_argument if its
/// width is not W.
template <int W>
const KernelTable<W>& kernels(Isa isa);

/// The W-wide kernels that selected_isa() (KDPACK_ISA, else the best ISA) allows: the ISA of
/// width W if the selected ISA is at least that one, otherwise the scalar references. Throws
/// as selected_isa() for a bad KDPACK_ISA.
template <int W>
const KernelTable<W>& kernels();

extern template const KernelTable<4>& kernels<4>(Isa);
extern template const KernelTable<8>& kernels<8>(Isa);
extern template const KernelTable<16>& kernels<16>(Isa);
extern template const KernelTable<4>& kernels<4>();
extern template const KernelTable<8>& kernels<8>();
extern template const KernelTable<16>& kernels<16>();

} // namespace kdpack
