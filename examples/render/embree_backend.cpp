#include "embree_backend.hpp"

namespace kdpack::render {

void EmbreeBackend::intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                              std::span<const LaneMask> masks) const {
    for (std::size_t i = 0; i < packets.size(); ++i)
        scene_.intersect(packets[i], hits[i], std::span<const int, kPacketWidth>(masks[i]),
                         tools::Coherence::coherent);
}

void EmbreeBackend::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    scene_.intersect1M(rays, hits, tools::Coherence::incoherent);
}

void EmbreeBackend::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const {
    scene_.occluded1M(rays, occluded, tools::Coherence::incoherent);
}

} // namespace kdpack::render
