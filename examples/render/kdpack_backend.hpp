// kdpack's Scene as a render backend: packets for primary rays, the stream API for the rest.
#pragma once

#include "backend.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::render {

class KdpackBackend final : public TraceBackend {
  public:
    /// Traces `scene`, which must outlive the backend.
    explicit KdpackBackend(const Scene& scene) : scene_(scene) {}
    std::string_view name() const override { return "kdpack"; }
    void intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                   std::span<const LaneMask> masks) const override;
    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const override;

  private:
    const Scene& scene_;
};

} // namespace kdpack::render
