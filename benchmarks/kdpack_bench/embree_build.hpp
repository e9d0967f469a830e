// Embree 3's side of the run: one device (threads=2, start_threads=1, set_affinity=0: see
// ../shared/EMBREE_NOTES.md), scenes of the same triangles at HIGH and MEDIUM build quality
// with the FAST (default) and ROBUST scene flags, their build times (after one warm-up build,
// median of `reps`) and their memory as Embree's memory monitor reports it.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "kdpack_tools/mesh_io.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace kdpack::bench {

class EmbreeEngine {
  public:
    /// Creates the device. Throws std::runtime_error if Embree reports an error.
    EmbreeEngine();
    ~EmbreeEngine();
    EmbreeEngine(const EmbreeEngine&) = delete;
    EmbreeEngine& operator=(const EmbreeEngine&) = delete;

    /// HIGH quality, default (FAST, not watertight) flags: the scene all Embree modes trace.
    RTCScene fast_high() const { return fast_high_; }
    /// MEDIUM quality (Embree's default), FAST flags.
    RTCScene fast_medium() const { return fast_medium_; }
    /// HIGH quality, RTC_SCENE_FLAG_ROBUST (watertight): the agreement reference.
    RTCScene robust_high() const { return robust_high_; }

    std::vector<BuildTiming> builds; ///< every configuration built, in build order
    std::size_t traced = 0;          ///< index in `builds` of fast_high()'s configuration

    /// Builds and times every configuration over `mesh` (which must outlive the engine:
    /// Embree shares its index buffer and a padded copy of its vertices).
    void build_all(const tools::Mesh& mesh, int reps, const Progress& progress);

  private:
    struct Memory {
        std::atomic<std::int64_t> current{0};
        std::atomic<std::int64_t> peak{0};
    };
    RTCScene build(const tools::Mesh& mesh, RTCBuildQuality quality, RTCSceneFlags flags);

    RTCDevice device_ = nullptr;
    std::vector<float> vertices_; ///< positions plus one float: Embree loads 16 bytes per vertex
    Memory memory_;
    RTCScene fast_high_ = nullptr, fast_medium_ = nullptr, robust_high_ = nullptr;
};

} // namespace kdpack::bench
