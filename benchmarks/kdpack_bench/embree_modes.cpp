#include "embree_modes.hpp"

#include <span>

#include "trace_loops.hpp"

namespace kdpack::bench {

namespace {

using tools::Coherence;

RTCIntersectContext context(bool coherent) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return ctx;
}

// rtcIntersectW / rtcOccludedW are called on the shared packet slot itself, which has the
// RTCRayHitW layout (static_asserts below). The adapter's packet calls copy the packet into
// an RTCRayHitW and back, a cost kdpack's packet calls do not pay; calling Embree on the
// slot keeps the per-packet overhead of both engines the same.
template <int W>
struct PacketCall;
template <>
struct PacketCall<4> {
    using RayHit = RTCRayHit4;
    using RayOnly = RTCRay4;
    static constexpr auto intersect = rtcIntersect4;
    static constexpr auto occluded = rtcOccluded4;
};
template <>
struct PacketCall<8> {
    using RayHit = RTCRayHit8;
    using RayOnly = RTCRay8;
    static constexpr auto intersect = rtcIntersect8;
    static constexpr auto occluded = rtcOccluded8;
};
template <>
struct PacketCall<16> {
    using RayHit = RTCRayHit16;
    using RayOnly = RTCRay16;
    static constexpr auto intersect = rtcIntersect16;
    static constexpr auto occluded = rtcOccluded16;
};

/// rtcIntersectW / rtcOccludedW on a packet slot. Each tile's loop gets its own copy, and so
/// its own context (rtcInitIntersectContext once per tile, not per packet).
template <int W>
class PacketQuery {
  public:
    using Call = PacketCall<W>;
    static_assert(sizeof(typename Call::RayHit) == sizeof(RayPacket<W>) + sizeof(HitPacket<W>),
                  "PacketSlot must have the RTCRayHitW layout");
    static_assert(offsetof(PacketSlot<W>, hits) == sizeof(RayPacket<W>));
    static_assert(alignof(typename Call::RayHit) <= alignof(PacketSlot<W>));

    PacketQuery(RTCScene scene, bool closest_hit, bool coherent)
        : scene_(scene), closest_hit_(closest_hit), context_(context(coherent)) {}
    void operator()(PacketSlot<W>& slot) {
        if (closest_hit_)
            Call::intersect(slot.valid, scene_, &context_,
                            reinterpret_cast<typename Call::RayHit*>(&slot.rays));
        else
            Call::occluded(slot.valid, scene_, &context_,
                           reinterpret_cast<typename Call::RayOnly*>(&slot.rays));
    }

  private:
    RTCScene scene_;
    bool closest_hit_;
    RTCIntersectContext context_;
};

/// "rtcIntersect16 coherent MEDIUM" and the like.
template <int W>
std::string packet_name(bool closest_hit, bool coherent, const std::string& suffix) {
    return (closest_hit ? "rtcIntersect" : "rtcOccluded") + std::to_string(W) +
           (coherent ? " coherent" : "") + suffix;
}

template <int W>
TraceMode packet_mode(const tools::EmbreeScene& embree, bool closest_hit, bool coherent,
                      const std::string& suffix) {
    return gathered_packet_mode<W>("embree", packet_name<W>(closest_hit, coherent, suffix),
                                   closest_hit,
                                   PacketQuery<W>(embree.handle(), closest_hit, coherent));
}

// The adapter's stream calls take the whole tile, as kdpack's stream calls do, and convert it
// to rtcIntersect1M/rtcOccluded1M streams of EmbreeScene::kStreamSize rays.
TraceMode stream_mode(const tools::EmbreeScene& scene, bool closest_hit, bool coherent,
                      const std::string& suffix) {
    const std::string tag = coherent ? " coherent" : "";
    const Coherence coherence = coherent ? Coherence::coherent : Coherence::incoherent;
    if (closest_hit) {
        return {"embree", "rtcIntersect1M" + tag + suffix,
                [&scene, coherence](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                    std::size_t e) {
                    const std::size_t n = e - b;
                    std::span<Hit> hits = std::span(scratch<Hit>(n)).first(n);
                    scene.intersect1M(rays.subspan(b, n), hits, coherence);
                    for (std::size_t i = 0; i < n; ++i)
                        out.set_closest(b + i, hits[i].valid(), hits[i]);
                }};
    }
    return {"embree", "rtcOccluded1M" + tag + suffix,
            [&scene, coherence](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                std::size_t e) {
                const std::size_t n = e - b;
                std::span<std::uint8_t> occluded = std::span(scratch<std::uint8_t>(n)).first(n);
                scene.occluded1M(rays.subspan(b, n), occluded, coherence);
                for (std::size_t i = 0; i < n; ++i)
                    out.prim[b + i] = occluded[i] != 0 ? TraceResults::kOccluded : kInvalidPrim;
            }};
}

} // namespace

TraceMode embree_single_mode(const tools::EmbreeScene& scene, bool closest_hit,
                             const std::string& suffix) {
    if (closest_hit) {
        return {
            "embree", "rtcIntersect1" + suffix,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_single_closest(rays, out, b, e, [&](Ray& ray, Hit& hit) {
                    return scene.intersect1(ray, hit);
                });
            }};
    }
    return {"embree", "rtcOccluded1" + suffix,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_single_any(rays, out, b, e,
                                 [&](const Ray& ray) { return scene.occluded1(ray); });
            }};
}

TraceMode embree_packet16_mode(const tools::EmbreeScene& scene, bool closest_hit, bool coherent,
                               const std::string& suffix) {
    return packet_mode<16>(scene, closest_hit, coherent, suffix);
}

template <int W>
TraceMode embree_kernel_mode(const tools::EmbreeScene& scene, bool closest_hit, bool coherent,
                             const PreparedPackets<W>& prepared) {
    return prepared_packet_mode<W>("embree", packet_name<W>(closest_hit, coherent, ""), closest_hit,
                                   prepared, PacketQuery<W>(scene.handle(), closest_hit, coherent));
}

template TraceMode embree_kernel_mode<4>(const tools::EmbreeScene&, bool, bool,
                                         const PreparedPackets<4>&);
template TraceMode embree_kernel_mode<8>(const tools::EmbreeScene&, bool, bool,
                                         const PreparedPackets<8>&);
template TraceMode embree_kernel_mode<16>(const tools::EmbreeScene&, bool, bool,
                                          const PreparedPackets<16>&);

std::vector<TraceMode> embree_modes(const tools::EmbreeScene& scene, bool closest_hit,
                                    bool coherent, const std::string& suffix) {
    return {embree_single_mode(scene, closest_hit, suffix),
            packet_mode<4>(scene, closest_hit, coherent, suffix),
            packet_mode<8>(scene, closest_hit, coherent, suffix),
            packet_mode<16>(scene, closest_hit, coherent, suffix),
            stream_mode(scene, closest_hit, coherent, suffix)};
}

} // namespace kdpack::bench
