#include "kdpack_backend.hpp"

#include <algorithm>
#include <array>
#include <cstddef>

namespace kdpack::render {

// The group query traces kGroupRays / kPacketWidth consecutive packets as one (the tile's
// packets are in Morton order, so those are 8 x 8 pixel blocks); it takes their lane masks
// as one flat array.
void KdpackBackend::intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                              std::span<const LaneMask> masks) const {
    constexpr std::size_t kGroup = kGroupRays / kPacketWidth;
    std::array<int, kGroupRays> flat;
    for (std::size_t first = 0; first < packets.size(); first += kGroup) {
        const std::size_t n = std::min(kGroup, packets.size() - first);
        for (std::size_t m = 0; m < n; ++m)
            std::copy(masks[first + m].begin(), masks[first + m].end(),
                      flat.begin() + static_cast<std::ptrdiff_t>(m * kPacketWidth));
        scene_.intersect<kPacketWidth>(packets.subspan(first, n), hits.subspan(first, n),
                                       std::span<const int>(flat.data(), n * kPacketWidth));
    }
}

void KdpackBackend::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    scene_.intersect(rays, hits, {.coherence = Coherence::incoherent});
}

void KdpackBackend::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const {
    scene_.occluded(rays, occluded);
}

} // namespace kdpack::render
