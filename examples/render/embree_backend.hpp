// Embree 3 as a render backend, through the tools layer's adapter (kdpack_tools/
// embree_scene.hpp), tracing exactly the rays kdpack gets: rtcIntersect16 on the primary
// packets (coherent context), rtcIntersect1M on the bounce stream and rtcOccluded1M on the
// shadow/AO stream (incoherent).
// The renderer's rays are valid by construction (finite origins and directions, tmin = 0),
// so they need no sanitize_for_embree() pass.
#pragma once

#include "backend.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/embree_scene.hpp"

namespace kdpack::render {

class EmbreeBackend final : public TraceBackend {
  public:
    /// Builds an Embree scene of `geometries` (geomID g for geometries[g], as kdpack::Scene
    /// numbers them): HIGH quality with the ROBUST (watertight) flag, the benchmark's
    /// agreement reference, since here image quality matters more than speed. Throws
    /// kdpack::Error if Embree reports an error.
    explicit EmbreeBackend(std::span<const SceneGeometry> geometries)
        : scene_(device_, geometries, tools::EmbreeQuality::high, tools::EmbreeFlags::robust) {}

    std::string_view name() const override { return "embree"; }
    double build_ms() const { return scene_.build_ms(); }
    void intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                   std::span<const LaneMask> masks) const override;
    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const override;

  private:
    tools::EmbreeDevice device_;
    tools::EmbreeScene scene_;
};

} // namespace kdpack::render
