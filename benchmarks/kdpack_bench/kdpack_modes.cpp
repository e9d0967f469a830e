#include "kdpack_modes.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>

#include "trace_loops.hpp"

namespace kdpack::bench {

namespace {

/// Scene::intersect<W> / occluded<W> on a packet slot.
template <int W>
struct PacketQuery {
    const Scene* scene;
    bool closest_hit;
    void operator()(PacketSlot<W>& slot) const {
        const std::span<const int, W> valid(slot.valid);
        if (closest_hit)
            scene->intersect<W>(slot.rays, slot.hits, valid);
        else
            scene->occluded<W>(slot.rays, valid);
    }
};

template <int W>
std::string packet_name() {
    return "packet" + std::to_string(W);
}

// `suffix` is appended to the mode's name.
template <int W>
TraceMode packet_mode(const Scene& scene, bool closest_hit, const std::string& suffix = "") {
    return gathered_packet_mode<W>("kdpack", packet_name<W>() + suffix, closest_hit,
                                   PacketQuery<W>{&scene, closest_hit});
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

constexpr int kGroupWidth = 16;

// The tile as 16-wide packets traced together by Scene's group queries (large coherent
// packets): `fill` makes the packets, as in the packet modes, into per-thread buffers; answers
// go to `*out` unless it is null (the timed kernel runs).
template <class Fill>
void trace_group(const Scene& scene, const Fill& fill, bool closest_hit, std::size_t b,
                 std::size_t e, TraceResults* out) {
    constexpr int W = kGroupWidth;
    const std::size_t packets = (e - b + W - 1) / W;
    std::span<RayPacket<W>> ray_packets = std::span(scratch<RayPacket<W>>(packets)).first(packets);
    std::span<HitPacket<W>> hit_packets = std::span(scratch<HitPacket<W>>(packets)).first(packets);
    std::span<int> valid = std::span(scratch<int>(packets * W)).first(packets * W);
    for (std::size_t m = 0; m < packets; ++m)
        fill(b + m * W, ray_packets[m], hit_packets[m], valid.data() + m * W);
    if (closest_hit)
        scene.intersect<W>(ray_packets, hit_packets, valid);
    else
        scene.occluded<W>(ray_packets, valid);
    if (out == nullptr) return;
    for (std::size_t m = 0; m < packets; ++m) {
        const std::size_t first = b + m * W;
        const int lanes = static_cast<int>(std::min<std::size_t>(W, e - first));
        store_answers<W>(ray_packets[m], hit_packets[m], lanes, closest_hit, *out, first);
    }
}

TraceMode group_mode(const Scene& scene, bool closest_hit) {
    return {"kdpack", "group16",
            [&scene, closest_hit](std::span<const Ray> rays, TraceResults& out, std::size_t b,
                                  std::size_t e) {
                trace_group(scene, GatherRays<kGroupWidth>{rays.first(e)}, closest_hit, b, e, &out);
            }};
}

} // namespace

std::vector<TraceMode> kdpack_modes(const Scene& scene, bool closest_hit) {
    return {single_mode(scene, closest_hit),    packet_mode<4>(scene, closest_hit),
            packet_mode<8>(scene, closest_hit), packet_mode<16>(scene, closest_hit),
            stream_mode(scene, closest_hit),    group_mode(scene, closest_hit)};
}

template <int W>
std::vector<TraceMode> kdpack_kernel_modes(const Scene& scene, bool closest_hit,
                                           const PreparedPackets<W>& prepared) {
    std::vector<TraceMode> modes = {prepared_packet_mode<W>(
        "kdpack", packet_name<W>(), closest_hit, prepared, PacketQuery<W>{&scene, closest_hit})};
    if constexpr (W == kGroupWidth) {
        modes.push_back(kernel_mode(
            "kdpack", "group16", prepared.ray_count(),
            [&scene, &prepared, closest_hit](TraceResults* out, std::size_t b, std::size_t e) {
                trace_group(scene, CopyPrepared<W>{prepared}, closest_hit, b, e, out);
            }));
    }
    return modes;
}

template std::vector<TraceMode> kdpack_kernel_modes<4>(const Scene&, bool,
                                                       const PreparedPackets<4>&);
template std::vector<TraceMode> kdpack_kernel_modes<8>(const Scene&, bool,
                                                       const PreparedPackets<8>&);
template std::vector<TraceMode> kdpack_kernel_modes<16>(const Scene&, bool,
                                                        const PreparedPackets<16>&);

std::vector<TraceMode> kdpack_watertight_modes(const Scene& watertight, bool closest_hit) {
    return {single_mode(watertight, closest_hit, "-watertight"),
            packet_mode<16>(watertight, closest_hit, "-watertight")};
}

} // namespace kdpack::bench
