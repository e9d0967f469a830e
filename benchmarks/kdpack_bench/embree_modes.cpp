#include "embree_modes.hpp"

#include <span>

#include "trace_loops.hpp"

namespace kdpack::bench {

namespace {

RTCIntersectContext context(bool coherent) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return ctx;
}

RTCRay to_rtc(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.tnear = ray.tmin;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.time = 0.0f;
    r.tfar = ray.tmax;
    r.mask = 0xffffffffu;
    r.id = 0;
    r.flags = 0;
    return r;
}

RTCRayHit to_rtc_hit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray = to_rtc(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

// rtcIntersectW / rtcOccludedW for W = 4, 8, 16 (PacketSlot<W> has the RTCRayHitW layout).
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

template <int W>
TraceMode packet_mode(RTCScene scene, bool closest_hit, bool coherent, const std::string& suffix) {
    using Call = PacketCall<W>;
    static_assert(sizeof(typename Call::RayHit) == sizeof(RayPacket<W>) + sizeof(HitPacket<W>),
                  "PacketSlot must have the RTCRayHitW layout");
    static_assert(alignof(typename Call::RayHit) <= alignof(PacketSlot<W>));
    const std::string tag = coherent ? " coherent" : "";
    if (closest_hit) {
        return {"embree", "rtcIntersect" + std::to_string(W) + tag + suffix,
                [scene, coherent](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                  std::size_t e) {
                    RTCIntersectContext ctx = context(coherent);
                    trace_packets_closest<W>(rays, out, b, e, [&](PacketSlot<W>& slot) {
                        Call::intersect(slot.valid, scene, &ctx,
                                        reinterpret_cast<typename Call::RayHit*>(&slot.rays));
                    });
                }};
    }
    return {"embree", "rtcOccluded" + std::to_string(W) + tag + suffix,
            [scene, coherent](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                              std::size_t e) {
                RTCIntersectContext ctx = context(coherent);
                trace_packets_any<W>(rays, out, b, e, [&](PacketSlot<W>& slot) {
                    Call::occluded(slot.valid, scene, &ctx,
                                   reinterpret_cast<typename Call::RayOnly*>(&slot.rays));
                });
            }};
}

// The stream call gets the whole tile through a per-thread AoS buffer, as kdpack's does.
TraceMode stream_mode(RTCScene scene, bool closest_hit, bool coherent, const std::string& suffix) {
    const std::string tag = coherent ? " coherent" : "";
    if (closest_hit) {
        return {"embree", "rtcIntersect1M" + tag + suffix,
                [scene, coherent](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                  std::size_t e) {
                    RTCIntersectContext ctx = context(coherent);
                    const std::size_t n = e - b;
                    std::vector<RTCRayHit>& buffer = scratch<RTCRayHit>(n);
                    for (std::size_t i = 0; i < n; ++i)
                        buffer[i] = to_rtc_hit(rays[b + i]);
                    rtcIntersect1M(scene, &ctx, buffer.data(), static_cast<unsigned>(n),
                                   sizeof(RTCRayHit));
                    for (std::size_t i = 0; i < n; ++i) {
                        const bool found = buffer[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
                        out.t[b + i] = found ? buffer[i].ray.tfar : kInfinity;
                        out.prim[b + i] = found ? buffer[i].hit.primID : kInvalidPrim;
                    }
                }};
    }
    return {"embree", "rtcOccluded1M" + tag + suffix,
            [scene, coherent](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                              std::size_t e) {
                RTCIntersectContext ctx = context(coherent);
                const std::size_t n = e - b;
                std::vector<RTCRay>& buffer = scratch<RTCRay>(n);
                for (std::size_t i = 0; i < n; ++i)
                    buffer[i] = to_rtc(rays[b + i]);
                rtcOccluded1M(scene, &ctx, buffer.data(), static_cast<unsigned>(n), sizeof(RTCRay));
                for (std::size_t i = 0; i < n; ++i)
                    out.prim[b + i] =
                        buffer[i].tfar == -kInfinity ? TraceResults::kOccluded : kInvalidPrim;
            }};
}

} // namespace

TraceMode embree_single_mode(RTCScene scene, bool closest_hit, const std::string& suffix) {
    if (closest_hit) {
        return {
            "embree", "rtcIntersect1" + suffix,
            [scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                RTCIntersectContext ctx = context(false);
                trace_single_closest(rays, out, b, e, [&](Ray& ray, Hit& hit) {
                    RTCRayHit rh = to_rtc_hit(ray);
                    rtcIntersect1(scene, &ctx, &rh);
                    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
                    hit = {rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
                    return true;
                });
            }};
    }
    return {"embree", "rtcOccluded1" + suffix,
            [scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                RTCIntersectContext ctx = context(false);
                trace_single_any(rays, out, b, e, [&](const Ray& ray) {
                    RTCRay r = to_rtc(ray);
                    rtcOccluded1(scene, &ctx, &r);
                    return r.tfar == -kInfinity;
                });
            }};
}

TraceMode embree_packet16_mode(RTCScene scene, bool closest_hit, bool coherent,
                               const std::string& suffix) {
    return packet_mode<16>(scene, closest_hit, coherent, suffix);
}

std::vector<TraceMode> embree_modes(RTCScene scene, bool closest_hit, bool coherent,
                                    const std::string& suffix) {
    return {embree_single_mode(scene, closest_hit, suffix),
            packet_mode<4>(scene, closest_hit, coherent, suffix),
            packet_mode<8>(scene, closest_hit, coherent, suffix),
            packet_mode<16>(scene, closest_hit, coherent, suffix),
            stream_mode(scene, closest_hit, coherent, suffix)};
}

} // namespace kdpack::bench
