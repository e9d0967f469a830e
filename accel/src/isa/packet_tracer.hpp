// The dispatch table of packet traversal: for each memory-packet width W, one table of
// function pointers per ISA that has an instantiation for it (accel/src/isa/scene_<isa>.cpp),
// plus the scalar fallback (scene.cpp). No xsimd here: safe in any translation unit.
//
// Which instantiation serves W on which ISA (packet_tracer<W>(isa), scene.cpp):
//   W = 4:  sse4 register packets on sse4, avx2 and avx512;
//   W = 8:  2 x sse4 on sse4, avx2 on avx2 and avx512;
//   W = 16: 4 x sse4 on sse4, 2 x avx2 on avx2, avx512 on avx512;
//   scalar: the single-ray traversal lane by lane.
#pragma once

#include <cstdint>

#include "kdpack/isa.hpp"
#include "kdpack/kd_tree.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::simd {
// Defined in kdpack/kd_packet_traversal.hpp, instantiated only in the per-ISA TUs.
template <bool AnyHit, bool Count, class Arch, int W>
std::uint32_t trace_memory_packet(const KdTree& tree, kdpack::RayPacket<W>& rays,
                                  kdpack::HitPacket<W>* hits, std::uint32_t valid,
                                  PacketTraversalStats* stats);
template <bool AnyHit, bool Count, class Arch, int W>
void trace_memory_group(const KdTree& tree, kdpack::RayPacket<W>* rays, kdpack::HitPacket<W>* hits,
                        const std::uint32_t* valid, int count, std::uint32_t* result,
                        PacketTraversalStats* stats);
} // namespace kdpack::simd

namespace kdpack::detail {

/// Packet traversal of W-wide memory packets on one ISA.
template <int W>
struct PacketTracer {
    /// Traces lanes `valid` (bitmask) of `rays`. Closest hit (`hits` non-null): records hits
    /// the Embree way and returns the lanes hit. Occlusion (`hits` null): returns the
    /// occluded lanes and writes nothing. The counting forms add their work to `*stats`
    /// (non-null) when KdTree::kStatsEnabled, and are the plain forms otherwise.
    using Trace = std::uint32_t (*)(const KdTree& tree, RayPacket<W>& rays, HitPacket<W>* hits,
                                    std::uint32_t valid, PacketTraversalStats* stats);
    /// Traces `count` packets (count * W <= kGroupRays) as one group: rays[m] with lanes
    /// valid[m], result[m] its lanes hit (`hits` non-null) or occluded (`hits` null), as
    /// Trace on each packet.
    using TraceGroup = void (*)(const KdTree& tree, RayPacket<W>* rays, HitPacket<W>* hits,
                                const std::uint32_t* valid, int count, std::uint32_t* result,
                                PacketTraversalStats* stats);
    Isa isa;
    Trace intersect, occluded, intersect_counted, occluded_counted;
    TraceGroup group_intersect, group_occluded, group_intersect_counted, group_occluded_counted;
};

/// A TraceGroup that traces the packets one by one with `TracePacket` (the scalar fallback).
template <auto TracePacket, int W>
void trace_one_by_one(const KdTree& tree, RayPacket<W>* rays, HitPacket<W>* hits,
                      const std::uint32_t* valid, int count, std::uint32_t* result,
                      PacketTraversalStats* stats) {
    for (int m = 0; m < count; ++m)
        result[m] = TracePacket(tree, rays[m], hits ? &hits[m] : nullptr, valid[m], stats);
}

/// The table of Arch's instantiations for W-wide memory packets.
template <class Arch, int W>
constexpr PacketTracer<W> make_packet_tracer(Isa isa) {
    using simd::trace_memory_group;
    using simd::trace_memory_packet;
    constexpr bool kCount = KdTree::kStatsEnabled;
    return {isa,
            &trace_memory_packet<false, false, Arch, W>,
            &trace_memory_packet<true, false, Arch, W>,
            &trace_memory_packet<false, kCount, Arch, W>,
            &trace_memory_packet<true, kCount, Arch, W>,
            &trace_memory_group<false, false, Arch, W>,
            &trace_memory_group<true, false, Arch, W>,
            &trace_memory_group<false, kCount, Arch, W>,
            &trace_memory_group<true, kCount, Arch, W>};
}

namespace sse4 {
extern const PacketTracer<4> kTracer4;
extern const PacketTracer<8> kTracer8;
extern const PacketTracer<16> kTracer16;
} // namespace sse4
namespace avx2 {
extern const PacketTracer<8> kTracer8;
extern const PacketTracer<16> kTracer16;
} // namespace avx2
namespace avx512 {
extern const PacketTracer<16> kTracer16;
} // namespace avx512

/// The best table for W-wide packets on `isa` (see the file comment). Precondition: `isa`
/// is supported (the Scene checked it).
template <int W>
const PacketTracer<W>& packet_tracer(Isa isa);

} // namespace kdpack::detail
