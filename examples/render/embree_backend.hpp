// Embree 3 as a render backend, tracing exactly the rays kdpack gets: rtcIntersect16 on the
// primary packets (the memory layouts are identical, kdpack/packet.hpp) and rtcOccluded1M on
// the shadow/AO stream.
#pragma once

#include <vector>

#include <embree3/rtcore.h>

#include "backend.hpp"
#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::render {

class EmbreeBackend final : public TraceBackend {
  public:
    /// Builds an Embree scene of `mesh` (HIGH quality, ROBUST flag: watertight, like the
    /// benchmark's agreement reference). `mesh` must outlive the backend (its index buffer is
    /// shared). Throws std::runtime_error if Embree reports an error.
    explicit EmbreeBackend(const tools::Mesh& mesh);
    ~EmbreeBackend() override;
    EmbreeBackend(const EmbreeBackend&) = delete;
    EmbreeBackend& operator=(const EmbreeBackend&) = delete;

    std::string_view name() const override { return "embree"; }
    void intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                   std::span<const LaneMask> masks) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const override;

  private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<float> vertices_; // the mesh's positions plus one float: Embree loads 16 bytes
};

} // namespace kdpack::render
