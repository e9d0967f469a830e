// Ray-for-ray comparison of two engines' answers on the same rays, the check every timing
// waits for. Two closest hits agree when both miss, or both hit at the same distance within
// the stated tolerance; a different primitive at an equal distance (a ray through a shared
// edge or vertex, or coincident triangles) is a tie, not a mismatch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kdpack/ray.hpp"

namespace kdpack::bench {

/// Per-ray answers of one engine/mode on one ray buffer. Closest-hit queries store the hit
/// distance, primitive, geometry and geometric normal (kInvalidPrim and +inf for a miss);
/// any-hit queries store kOccluded in `prim` for an occluded ray and leave `t` at +inf.
struct TraceResults {
    static constexpr std::uint32_t kOccluded = 0;
    std::vector<float> t;
    std::vector<std::uint32_t> prim;
    std::vector<std::uint32_t> geom;
    std::vector<Vec3> ng;

    explicit TraceResults(std::size_t rays = 0)
        : t(rays, kInfinity), prim(rays, kInvalidPrim), geom(rays, kInvalidPrim), ng(rays) {}
    std::size_t size() const { return prim.size(); }
    bool hit(std::size_t i) const { return prim[i] != kInvalidPrim; }
    /// Records ray i's closest hit, `hit` if `found`, else a miss.
    void set_closest(std::size_t i, bool found, const Hit& hit) {
        t[i] = found ? hit.t : kInfinity;
        prim[i] = found ? hit.prim : kInvalidPrim;
        geom[i] = found ? hit.geom : kInvalidPrim;
        ng[i] = found ? hit.Ng : Vec3{};
    }
    /// The closest-hit answers (t, prim) of full hits (a miss is Hit{}).
    static TraceResults from_hits(std::span<const Hit> hits);
};

/// Distance tolerance: |t_a - t_b| <= relative * max(t_a, t_b) + absolute / |D|, with
/// `absolute` a length (a small fraction of the scene diagonal) so that hits near the origin
/// of a ray are not judged by a relative test alone.
struct Tolerance {
    double relative = 1e-4;
    double absolute = 0.0;
};

/// The counts printed for every workload and written to the JSON report.
struct Agreement {
    std::size_t rays = 0;
    std::size_t hit_mismatch = 0;  ///< one hit (occluded), the other missed (not occluded)
    std::size_t prim_mismatch = 0; ///< both hit, different primitive, distance beyond tolerance
    std::size_t prim_ties = 0;     ///< both hit, different primitive, distance within tolerance
    std::size_t geom_mismatch = 0; ///< both hit the same primitive, different geometry id
    double max_rel_t_err = 0.0;    ///< over rays where both hit and are not a prim_mismatch
    /// Largest |Ng_a / |Ng_a| - Ng_b / |Ng_b|| (the distance of the unit normals, about their
    /// angle in radians) over rays where both hit the same primitive; infinite for a zero or
    /// non-finite normal.
    double max_ng_err = 0.0;
    std::vector<std::size_t> examples; ///< indices of the first few mismatching rays

    /// (hit_mismatch + prim_mismatch + geom_mismatch) / rays, 0 for no rays.
    double mismatch_fraction() const;
    /// Whether the mismatch fraction is at most `limit` (the project's limit is 0.01 %).
    bool passes(double limit = 1e-4) const { return mismatch_fraction() <= limit; }
    /// Keeps the worst of each count of `this` and `other` (rays must be equal).
    void merge_worst(const Agreement& other);
};

/// Compares `candidate` with `reference` on `rays`. `closest_hit` selects whether distances
/// and primitives are compared or only occluded/not occluded.
Agreement compare(std::span<const Ray> rays, const TraceResults& reference,
                  const TraceResults& candidate, bool closest_hit, const Tolerance& tolerance);

} // namespace kdpack::bench
