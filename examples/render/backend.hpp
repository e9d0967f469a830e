// The tracer a render runs on. The render loop hands it whole batches -- all primary packets
// of a tile, then the tile's shadow, AO or bounce rays of one path depth as one stream -- so
// the one virtual call per batch of hundreds of rays costs nothing measurable, and kdpack and
// Embree get the same rays in the same order.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"

namespace kdpack::render {

/// Rays per primary packet: 4 x 4 pixels.
inline constexpr int kPacketWidth = 16;
using PrimaryPacket = RayPacket<kPacketWidth>;
using PrimaryHits = HitPacket<kPacketWidth>;
/// Embree-style lane masks: -1 traced, 0 ignored.
using LaneMask = std::array<int, kPacketWidth>;

class TraceBackend {
  public:
    virtual ~TraceBackend() = default;
    /// "kdpack" or "embree".
    virtual std::string_view name() const = 0;
    /// Closest hits of packets[i] under masks[i], the rtcIntersect16 contract (kdpack/packet.hpp):
    /// hits must be cleared, a hit writes t into the ray's tfar.
    virtual void intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                           std::span<const LaneMask> masks) const = 0;
    /// hits[i] = the closest hit of rays[i] (geom, prim, t, u, v, Ng), or Hit{} on a miss;
    /// incoherent rays (diffuse bounces), the stream API.
    virtual void intersect(std::span<const Ray> rays, std::span<Hit> hits) const = 0;
    /// occluded[i] = 1 if rays[i] hits anything within [tmin, tmax], else 0.
    virtual void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const = 0;
};

} // namespace kdpack::render
