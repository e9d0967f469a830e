// The per-tile loops both engines run, so that kdpack and Embree pay exactly the same for
// reading rays from the shared buffer and writing answers back: single rays, W-wide packets
// (gathered into Embree's RTCRayHitW layout, which kdpack's RayPacket/HitPacket share) and
// streams through a per-thread scratch buffer. Only the query call differs between engines.
// The "-kernel" modes run the same packet loop on packets prepared before the timed runs
// (PreparedPackets): each timed run copies every prepared packet whole and calls the engine,
// without gathering lanes from the ray buffer or writing answers back.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "agreement.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "trace_mode.hpp"

namespace kdpack::bench {

/// A packet with its hits directly behind its rays (the RTCRayHitW layout) and the valid
/// mask of Embree's packet calls (-1 active, 0 inactive).
template <int W>
struct alignas(64) PacketSlot {
    RayPacket<W> rays;
    HitPacket<W> hits;
    alignas(64) int valid[W];
};

/// Fills `slot` with rays[begin, begin + W) (fewer at the end of the buffer: the remaining
/// lanes are inactive and hold a harmless ray). Hits are cleared. Returns the active lanes.
template <int W>
int load_packet(std::span<const Ray> rays, std::size_t begin, RayPacket<W>& packet,
                HitPacket<W>& hits, int* valid) {
    const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - begin));
    for (int i = 0; i < W; ++i) {
        // Inactive lanes get an empty window at the origin: never traced, never an Embree
        // assertion.
        const Ray ray = i < n ? rays[begin + i] : Ray{{0, 0, 0}, {0, 0, 1}, 0.0f, 0.0f};
        set_ray(packet, i, ray);
        packet.time[i] = 0.0f;
        packet.mask[i] = 0xffffffffu;
        packet.id[i] = static_cast<std::uint32_t>(i);
        packet.flags[i] = 0;
        valid[i] = i < n ? -1 : 0;
    }
    clear_hits(hits);
    return n;
}

template <int W>
int load_packet(std::span<const Ray> rays, std::size_t begin, PacketSlot<W>& slot) {
    return load_packet<W>(rays, begin, slot.rays, slot.hits, slot.valid);
}

/// Closest hits, one ray at a time: query(Ray&, Hit&) -> bool.
template <class Query>
void trace_single_closest(std::span<const Ray> rays, TraceResults& out, std::size_t begin,
                          std::size_t end, const Query& query) {
    for (std::size_t i = begin; i < end; ++i) {
        Ray ray = rays[i];
        Hit hit;
        const bool found = query(ray, hit);
        out.set_closest(i, found, hit);
    }
}

/// Occlusion, one ray at a time: query(const Ray&) -> bool.
template <class Query>
void trace_single_any(std::span<const Ray> rays, TraceResults& out, std::size_t begin,
                      std::size_t end, const Query& query) {
    for (std::size_t i = begin; i < end; ++i)
        out.prim[i] = query(rays[i]) ? TraceResults::kOccluded : kInvalidPrim;
}

/// Writes the answers of lanes [0, lanes) of a traced packet to out[first, first + lanes):
/// closest hits, or occlusion (both engines mark an occluded lane with tfar = -inf).
template <int W>
void store_answers(const RayPacket<W>& rays, const HitPacket<W>& hits, int lanes, bool closest_hit,
                   TraceResults& out, std::size_t first) {
    if (closest_hit) {
        for (int i = 0; i < lanes; ++i)
            out.set_closest(first + i, hits.prim_id[i] != kInvalidPrim, hit_at(rays, hits, i));
        return;
    }
    for (int i = 0; i < lanes; ++i)
        out.prim[first + i] = rays.tfar[i] == -kInfinity ? TraceResults::kOccluded : kInvalidPrim;
}

/// Packet source of the whole-call timings: each packet gathered lane by lane from the shared
/// ray buffer (`rays` ends where the tile ends).
template <int W>
struct GatherRays {
    std::span<const Ray> rays;
    /// Makes the packet of rays [first, first + W); returns its active lanes.
    int operator()(std::size_t first, RayPacket<W>& packet, HitPacket<W>& hits, int* valid) const {
        return load_packet<W>(rays, first, packet, hits, valid);
    }
};

/// Every W-wide packet of a ray buffer, gathered once before the kernel timings: packet m
/// holds rays [m W, m W + W), as the packets of a tile are when tiles are multiples of W
/// rays (--tile is a multiple of 16).
template <int W>
class PreparedPackets {
  public:
    explicit PreparedPackets(std::span<const Ray> rays)
        : slots_((rays.size() + W - 1) / W), rays_(rays.size()) {
        for (std::size_t m = 0; m < slots_.size(); ++m)
            load_packet<W>(rays, m * W, slots_[m]);
    }
    std::size_t ray_count() const { return rays_; }
    const PacketSlot<W>& slot(std::size_t m) const { return slots_[m]; }

  private:
    std::vector<PacketSlot<W>> slots_;
    std::size_t rays_;
};

/// Packet source of the kernel timings: a copy of the whole prepared packet (rays, cleared
/// hits, valid mask), fresh for every run because both engines' queries write tfar and hits.
template <int W>
struct CopyPrepared {
    const PreparedPackets<W>& prepared;
    int operator()(std::size_t first, RayPacket<W>& packet, HitPacket<W>& hits, int* valid) const {
        const PacketSlot<W>& slot = prepared.slot(first / W);
        packet = slot.rays;
        hits = slot.hits;
        std::copy_n(slot.valid, W, valid);
        return static_cast<int>(std::min<std::size_t>(W, prepared.ray_count() - first));
    }
};

/// W rays at a time over [begin, end): `fill` makes each packet, query(PacketSlot<W>&) traces
/// its active lanes, and the answers go to `*out` (not read back when `out` is null: the timed
/// kernel runs; the engine calls are opaque to the compiler, Embree's shared library and
/// kdpack's per-ISA tracer table, so answers nobody reads are still computed). `query` is a
/// per-tile copy, free to keep per-tile state (Embree's context).
template <int W, class Fill, class Query>
void trace_packets(const Fill& fill, Query query, bool closest_hit, std::size_t begin,
                   std::size_t end, TraceResults* out) {
    PacketSlot<W> slot;
    for (std::size_t first = begin; first < end; first += W) {
        const int lanes = fill(first, slot.rays, slot.hits, slot.valid);
        query(slot);
        if (out != nullptr) store_answers<W>(slot.rays, slot.hits, lanes, closest_hit, *out, first);
    }
}

/// An engine's W-wide packet mode: query(PacketSlot<W>&) traces the active lanes of packets
/// gathered from the ray buffer in every run.
template <int W, class Query>
TraceMode gathered_packet_mode(const std::string& engine, const std::string& mode, bool closest_hit,
                               Query query) {
    return {engine, mode,
            [query, closest_hit](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                 std::size_t e) {
                trace_packets<W>(GatherRays<W>{rays.first(e)}, query, closest_hit, b, e, &out);
            }};
}

/// The "-kernel" variant of a mode: trace(TraceResults* out, begin, end) traces rays
/// [begin, end) of the buffer `prepared_rays` rays long that its packets were prepared from.
/// The validated run reads the answers back into `out`; the timed runs pass nullptr, so that
/// they time the packet copies and the engine calls alone.
template <class Trace>
TraceMode kernel_mode(const std::string& engine, const std::string& mode, std::size_t prepared_rays,
                      Trace trace) {
    TraceMode kernel{engine, mode + "-kernel",
                     [trace, prepared_rays](std::span<const Ray> rays, TraceResults& out,
                                            std::size_t b, std::size_t e) {
                         if (rays.size() != prepared_rays)
                             throw std::logic_error("kernel mode run on another ray buffer");
                         trace(&out, b, e);
                     }};
    kernel.timed_tile = [trace](std::span<const Ray>, TraceResults&, std::size_t b, std::size_t e) {
        trace(nullptr, b, e);
    };
    kernel.kernel = true;
    return kernel;
}

/// The kernel variant of gathered_packet_mode(engine, mode, closest_hit, query) on `prepared`
/// (which must outlive the mode).
template <int W, class Query>
TraceMode prepared_packet_mode(const std::string& engine, const std::string& mode, bool closest_hit,
                               const PreparedPackets<W>& prepared, Query query) {
    return kernel_mode(
        engine, mode, prepared.ray_count(),
        [&prepared, query, closest_hit](TraceResults* out, std::size_t b, std::size_t e) {
            trace_packets<W>(CopyPrepared<W>{prepared}, query, closest_hit, b, e, out);
        });
}

/// A buffer per tracing thread that keeps its capacity between tiles and runs, so that
/// stream calls do not allocate once warmed up.
template <class T>
std::vector<T>& scratch(std::size_t size) {
    thread_local std::vector<T> buffer;
    if (buffer.size() < size) buffer.resize(size);
    return buffer;
}

} // namespace kdpack::bench
