// The per-tile loops both engines run, so that kdpack and Embree pay exactly the same for
// reading rays from the shared buffer and writing answers back: single rays, W-wide packets
// (gathered into Embree's RTCRayHitW layout, which kdpack's RayPacket/HitPacket share) and
// streams through a per-thread scratch buffer. Only the query call differs between engines.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "agreement.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"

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

/// Closest hits, W rays at a time: query(PacketSlot<W>&) traces the active lanes.
template <int W, class Query>
void trace_packets_closest(std::span<const Ray> rays, TraceResults& out, std::size_t begin,
                           std::size_t end, const Query& query) {
    PacketSlot<W> slot;
    for (std::size_t b = begin; b < end; b += W) {
        const int n = load_packet<W>(rays.first(end), b, slot);
        query(slot);
        for (int i = 0; i < n; ++i)
            out.set_closest(b + i, slot.hits.prim_id[i] != kInvalidPrim,
                            hit_at(slot.rays, slot.hits, i));
    }
}

/// Occlusion, W rays at a time: both engines mark an occluded lane with tfar = -inf.
template <int W, class Query>
void trace_packets_any(std::span<const Ray> rays, TraceResults& out, std::size_t begin,
                       std::size_t end, const Query& query) {
    PacketSlot<W> slot;
    for (std::size_t b = begin; b < end; b += W) {
        const int n = load_packet<W>(rays.first(end), b, slot);
        query(slot);
        for (int i = 0; i < n; ++i)
            out.prim[b + i] =
                slot.rays.tfar[i] == -kInfinity ? TraceResults::kOccluded : kInvalidPrim;
    }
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
