// Embree 3's side of the run, through the support adapter (kdpack_tools/embree_scene.hpp):
// one device (threads=2, start_threads=1, set_affinity=0: ../shared/EMBREE_NOTES.md) and
// scenes of the same triangles at HIGH and MEDIUM build quality with the FAST (default) and
// ROBUST scene flags, with their build times (one warm-up build first, then the median of
// `reps`) and their memory as Embree's memory monitor reports it.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack_tools/embree_scene.hpp"
#include "kdpack_tools/progress.hpp"
#include "report.hpp"

namespace kdpack::bench {

class EmbreeEngine {
  public:
    /// HIGH quality, FAST (default, not watertight) flags: the scene every Embree mode traces.
    const tools::EmbreeScene& fast_high() const { return *fast_high_; }
    /// MEDIUM quality (Embree's default), FAST flags.
    const tools::EmbreeScene& fast_medium() const { return *fast_medium_; }
    /// HIGH quality, ROBUST (watertight) flags: the agreement reference.
    const tools::EmbreeScene& robust_high() const { return *robust_high_; }

    std::vector<BuildTiming> builds; ///< every configuration built, in build order
    std::size_t traced = 0;          ///< index in `builds` of fast_high()'s configuration

    /// Builds and times HIGH/FAST, MEDIUM/FAST, HIGH/ROBUST and MEDIUM/ROBUST scenes of
    /// `geometries` (geomID = index, as kdpack's geom_id). Throws kdpack::Error if Embree
    /// reports an error.
    void build_all(std::span<const SceneGeometry> geometries, int reps,
                   const tools::Progress& progress);

  private:
    tools::EmbreeDevice device_;
    std::unique_ptr<tools::EmbreeScene> fast_high_, fast_medium_, robust_high_;
};

} // namespace kdpack::bench
