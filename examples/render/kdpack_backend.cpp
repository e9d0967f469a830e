#include "kdpack_backend.hpp"

namespace kdpack::render {

void KdpackBackend::intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                              std::span<const LaneMask> masks) const {
    for (std::size_t i = 0; i < packets.size(); ++i)
        scene_.intersect(packets[i], hits[i], std::span<const int, kPacketWidth>(masks[i]));
}

void KdpackBackend::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const {
    scene_.occluded(rays, occluded);
}

} // namespace kdpack::render
