// The compiled SIMD kernels and their run-time dispatch. No xsimd here: this header is safe
// in any translation unit.
//
// Every hot kernel has one non-inline, non-template entry point per ISA working on memory
// packets and blocks, with a stable name (so the vectorization guard can find it in the
// object code and benchmarks can call it):
//     kdpack::simd::sse4::<kernel>     4 lanes, xsimd::sse4_2 (kernels/src/simd/isa_sse4.cpp)
//     kdpack::simd::avx2::<kernel>     8 lanes, xsimd::fma3<avx2> (kernels/src/simd/isa_avx2.cpp)
//     kdpack::simd::avx512::<kernel>  16 lanes, xsimd::avx512bw (kernels/src/simd/isa_avx512.cpp)
// The register-level templates they instantiate are in triangle_kernels.hpp, slab_kernels.hpp
// and sphere_kernels.hpp. Calling an ISA's entry point on a CPU without that ISA is undefined
// (illegal instruction): go through kernels<W>(isa), which checks.
//
// Lane masks are bitmasks: bit i stands for lane i of the packet. Closest-hit entry points
// return the lanes whose hit they updated; any-hit entry points the lanes found occluded.
#pragma once

#include <cstdint>
#include <span>

#include "kdpack/box.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack/triangle_accel.hpp"

namespace kdpack::simd {

/// The kernels for W-wide packets and blocks of one ISA, as function pointers.
template <int W>
struct Kernels {
    Isa isa;
    /// Closest hit of each active lane over `tris` in order (t < current hit, ties keep the
    /// earlier); hits recorded the Embree way (kdpack/packet.hpp).
    std::uint32_t (*intersect_packet_triangles)(kdpack::RayPacket<W>& rays,
                                                kdpack::HitPacket<W>& hits, std::uint32_t active,
                                                std::span<const PrecomputedTriangle> tris);
    /// Active lanes hit by any of `tris` within [tnear, tfar].
    std::uint32_t (*occluded_packet_triangles)(const kdpack::RayPacket<W>& rays,
                                               std::uint32_t active,
                                               std::span<const PrecomputedTriangle> tris);
    /// Closest hit of one ray over the blocks' real lanes (scalar rule: tmin <= t <= tmax,
    /// t < hit.t); true iff `hit` was updated.
    bool (*intersect_ray_blocks)(const Ray& ray, Hit& hit,
                                 std::span<const TriangleBlock<W>> blocks);
    /// Whether one ray hits any real lane of the blocks within [tmin, tmax].
    bool (*occluded_ray_blocks)(const Ray& ray, std::span<const TriangleBlock<W>> blocks);
    /// Closest hit of each active lane over the blocks' real lanes, in storage order.
    std::uint32_t (*intersect_packet_blocks)(kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits,
                                             std::uint32_t active,
                                             std::span<const TriangleBlock<W>> blocks);
    /// Active lanes hit by any real lane of the blocks within [tnear, tfar].
    std::uint32_t (*occluded_packet_blocks)(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                            std::span<const TriangleBlock<W>> blocks);
    /// kdpack::intersect(box, ray) per active lane; returns the non-empty lanes. `out` gets
    /// every lane's interval (Interval{} for empty or inactive lanes).
    std::uint32_t (*intersect_packet_box)(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                          const Box3& box, kdpack::IntervalPacket<W>& out);
    /// kdpack::intersect(sphere, ray) per active lane; same conventions as the box.
    std::uint32_t (*intersect_packet_sphere)(const kdpack::RayPacket<W>& rays, std::uint32_t active,
                                             const Sphere& sphere, kdpack::IntervalPacket<W>& out);
};

/// The W-wide kernels of `isa`: the scalar references (a loop over lanes) for Isa::scalar,
/// which exist for every W; otherwise `isa` must be the ISA of width W (sse4: 4, avx2: 8,
/// avx512: 16). Throws kdpack::Error: unsupported_isa if this CPU/OS cannot run `isa`,
/// invalid_argument if its width is not W.
template <int W>
const Kernels<W>& kernels(Isa isa);

/// The W-wide kernels that selected_isa() (KDPACK_ISA, else the best ISA) allows: the ISA of
/// width W if the selected ISA is at least that one, otherwise the scalar references. Throws
/// as selected_isa() for a bad KDPACK_ISA.
template <int W>
const Kernels<W>& kernels();

extern template const Kernels<4>& kernels<4>(Isa);
extern template const Kernels<8>& kernels<8>(Isa);
extern template const Kernels<16>& kernels<16>(Isa);
extern template const Kernels<4>& kernels<4>();
extern template const Kernels<8>& kernels<8>();
extern template const Kernels<16>& kernels<16>();

// The entry points: the same eight kernels per ISA, each at its own width kWidth.
namespace sse4 {
inline constexpr int kWidth = 4;
#include "kdpack/simd/entry_points.inc"
} // namespace sse4
namespace avx2 {
inline constexpr int kWidth = 8;
#include "kdpack/simd/entry_points.inc"
} // namespace avx2
namespace avx512 {
inline constexpr int kWidth = 16;
#include "kdpack/simd/entry_points.inc"
} // namespace avx512

} // namespace kdpack::simd
