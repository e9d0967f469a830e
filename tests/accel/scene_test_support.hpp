// Helpers shared by the Scene, packet and stream tests.
#pragma once

#include <vector>

#include "kd_test_support.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::test {

/// Every ISA this CPU and OS run, scalar first.
inline std::vector<Isa> runnable_isas() {
    std::vector<Isa> isas;
    for (Isa isa : kAllIsas)
        if (isa_supported(isa)) isas.push_back(isa);
    return isas;
}

/// A scene forced to `isa`.
inline Scene scene_with_isa(const MeshView& mesh, Isa isa) {
    SceneOptions options;
    options.isa = isa;
    return Scene(mesh, options);
}

/// Whether `prim` is hit by `ray` at exactly t: a true tie with whatever prim was expected.
inline bool hits_at(const BruteForce& reference, std::uint32_t prim, const Ray& ray, float t) {
    const PrecomputedTriangle* tri = reference.find(prim);
    Hit hit;
    return tri != nullptr && intersect(*tri, ray, hit) && hit.t == t;
}

/// Whether `got` is the same closest hit as the single-ray `expected`: both misses, or the
/// same t bit for bit and the same (prim, u, v), or another prim hit at exactly that t.
inline bool same_closest_hit(const BruteForce& reference, const Ray& ray, const Hit& got,
                             const Hit& expected) {
    if (got.valid() != expected.valid()) return false;
    if (!got.valid()) return true;
    if (got.t != expected.t) return false;
    if (got.prim == expected.prim) return got.u == expected.u && got.v == expected.v;
    return hits_at(reference, got.prim, ray, got.t);
}

} // namespace kdpack::test
