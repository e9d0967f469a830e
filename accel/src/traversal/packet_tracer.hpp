// The dispatch table of packet traversal: for each memory-packet width W, a table of function
// pointers per ISA whose register packets divide W (the TUs generated from
// traversal_isa.cpp.in), plus the scalar fallback (scene.cpp). No xsimd here: safe in any
// translation unit.
//
// Which instantiation serves W on which ISA (packet_tracer<W>(isa), scene.cpp): the widest
// ISA at or below the scene's whose register width divides W, i.e.
//   W = 4:  sse4 register packets on sse4, avx2 and avx512;
//   W = 8:  2 x sse4 on sse4, avx2 on avx2 and avx512;
//   W = 16: 4 x sse4 on sse4, 2 x avx2 on avx2, avx512 on avx512;
//   scalar: the single-ray traversal lane by lane.
#pragma once

#include <cstdint>

#include "kd_tree.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/query.hpp"

namespace kdpack::detail {

/// Packet traversal of W-wide memory packets on one ISA.
template <int W>
struct PacketTracer {
    /// Traces lanes `valid` (bitmask) of `rays`. Closest hit (`hits` non-null): records hits
    /// the Embree way and returns the lanes hit. Occlusion (`hits` null): returns the
    /// occluded lanes and writes nothing. The counted forms add their work to `*stats`.
    using Trace = std::uint32_t (*)(const KdTree& tree, RayPacket<W>& rays, HitPacket<W>* hits,
                                    std::uint32_t valid, TraversalStats* stats);
    /// Traces `count` packets (count * W <= kGroupRays) as one coherent group: rays[m] with
    /// lanes valid[m], result[m] its lanes hit (`hits` non-null) or occluded (`hits` null),
    /// as Trace on each packet.
    using TraceGroup = void (*)(const KdTree& tree, RayPacket<W>* rays, HitPacket<W>* hits,
                                const std::uint32_t* valid, int count, std::uint32_t* result,
                                TraversalStats* stats);
    Isa isa;
    Trace intersect, occluded, intersect_counted, occluded_counted;
    TraceGroup group_intersect, group_occluded, group_intersect_counted, group_occluded_counted;

    /// The packet entry point for a query: occlusion or closest hit, counted or not.
    Trace trace(bool any_hit, bool counted) const {
        return any_hit ? (counted ? occluded_counted : occluded)
                       : (counted ? intersect_counted : intersect);
    }
    /// The group entry point for a query.
    TraceGroup trace_group(bool any_hit, bool counted) const {
        return any_hit ? (counted ? group_occluded_counted : group_occluded)
                       : (counted ? group_intersect_counted : group_intersect);
    }
};

/// The tracers of one SIMD ISA for the memory widths its register width divides (null for
/// the others).
struct IsaTracers {
    const PacketTracer<4>* w4;
    const PacketTracer<8>* w8;
    const PacketTracer<16>* w16;

    template <int W>
    const PacketTracer<W>* get() const {
        if constexpr (W == 4)
            return w4;
        else if constexpr (W == 8)
            return w8;
        else
            return w16;
    }
};

/// The tracers of SIMD ISA I, defined in the TU generated for it.
template <Isa I>
const IsaTracers& isa_tracers();
template <>
const IsaTracers& isa_tracers<Isa::sse4>();
template <>
const IsaTracers& isa_tracers<Isa::avx2>();
template <>
const IsaTracers& isa_tracers<Isa::avx512>();

/// The best table for W-wide packets on `isa` (see the file comment). Precondition: `isa`
/// is supported (the Scene checked it).
template <int W>
const PacketTracer<W>& packet_tracer(Isa isa);

} // namespace kdpack::detail
