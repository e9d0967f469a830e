#include "kdpack_modes.hpp"

#include <cstdint>
#include <span>

#include "trace_loops.hpp"

namespace kdpack::bench {

namespace {

// `suffix` is appended to the mode's name.
template <int W>
TraceMode packet_mode(const Scene& scene, bool closest_hit, const std::string& suffix = "") {
    const std::string name = "packet" + std::to_string(W) + suffix;
    if (closest_hit) {
        return {
            "kdpack", name,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_packets_closest<W>(rays, out, b, e, [&](PacketSlot<W>& slot) {
                    scene.intersect<W>(slot.rays, slot.hits, std::span<const int, W>(slot.valid));
                });
            }};
    }
    return {"kdpack", name,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_packets_any<W>(rays, out, b, e, [&](PacketSlot<W>& slot) {
                    scene.occluded<W>(slot.rays, std::span<const int, W>(slot.valid));
                });
            }};
}

TraceMode single_mode(const Scene& scene, bool closest_hit, const std::string& suffix = "") {
    if (closest_hit) {
        return {
            "kdpack", "single" + suffix,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_single_closest(rays, out, b, e,
                                     [&](Ray& ray, Hit& hit) { return scene.intersect(ray, hit); });
            }};
    }
    return {"kdpack", "single" + suffix,
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                trace_single_any(rays, out, b, e,
                                 [&](const Ray& ray) { return scene.occluded(ray); });
            }};
}

// The stream call gets the whole tile; its answers go through a per-thread buffer, as
// Embree's rtcIntersect1M answers do.
TraceMode stream_mode(const Scene& scene, bool closest_hit) {
    if (closest_hit) {
        return {
            "kdpack", "stream",
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                const std::size_t n = e - b;
                std::span<Hit> hits = std::span(scratch<Hit>(n)).first(n);
                scene.intersect(rays.subspan(b, n), hits);
                for (std::size_t i = 0; i < n; ++i)
                    out.set_closest(b + i, hits[i].valid(), hits[i]);
            }};
    }
    return {"kdpack", "stream",
            [&scene](std::span<const Ray> rays, TraceResults& out, std::size_t b, std::size_t e) {
                const std::size_t n = e - b;
                std::span<std::uint8_t> occluded = std::span(scratch<std::uint8_t>(n)).first(n);
                scene.occluded(rays.subspan(b, n), occluded);
                for (std::size_t i = 0; i < n; ++i)
                    out.prim[b + i] = occluded[i] != 0 ? TraceResults::kOccluded : kInvalidPrim;
            }};
}

// The tile as 16-wide packets traced together by Scene's group queries (large coherent
// packets); the packets are loaded and read back as in the packet modes.
TraceMode group_mode(const Scene& scene, bool closest_hit) {
    constexpr int W = 16;
    return {"kdpack", "group16",
            [&scene, closest_hit](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                  std::size_t e) {
                const std::size_t packets = (e - b + W - 1) / W;
                std::span<RayPacket<W>> ray_packets =
                    std::span(scratch<RayPacket<W>>(packets)).first(packets);
                std::span<HitPacket<W>> hit_packets =
                    std::span(scratch<HitPacket<W>>(packets)).first(packets);
                std::span<int> valid = std::span(scratch<int>(packets * W)).first(packets * W);
                for (std::size_t m = 0; m < packets; ++m)
                    load_packet<W>(rays.first(e), b + m * W, ray_packets[m], hit_packets[m],
                                   valid.data() + m * W);
                if (closest_hit)
                    scene.intersect<W>(ray_packets, hit_packets, valid);
                else
                    scene.occluded<W>(ray_packets, valid);
                for (std::size_t i = 0; i < e - b; ++i) {
                    const RayPacket<W>& r = ray_packets[i / W];
                    const int lane = static_cast<int>(i % W);
                    if (closest_hit) {
                        const HitPacket<W>& h = hit_packets[i / W];
                        out.set_closest(b + i, h.prim_id[lane] != kInvalidPrim, hit_at(r, h, lane));
                    } else {
                        out.prim[b + i] =
                            r.tfar[lane] == -kInfinity ? TraceResults::kOccluded : kInvalidPrim;
                    }
                }
            }};
}

} // namespace

std::vector<TraceMode> kdpack_modes(const Scene& scene, bool closest_hit) {
    return {single_mode(scene, closest_hit),    packet_mode<4>(scene, closest_hit),
            packet_mode<8>(scene, closest_hit), packet_mode<16>(scene, closest_hit),
            stream_mode(scene, closest_hit),    group_mode(scene, closest_hit)};
}

std::vector<TraceMode> kdpack_watertight_modes(const Scene& watertight, bool closest_hit) {
    return {single_mode(watertight, closest_hit, "-watertight"),
            packet_mode<16>(watertight, closest_hit, "-watertight")};
}

} // namespace kdpack::bench
