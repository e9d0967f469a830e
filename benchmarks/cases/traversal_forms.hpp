// The query forms of kdpack::Scene over one list of rays: single rays, W-wide packets, coherent
// groups of W-wide packets and the stream, each for closest hit and occlusion. Shared by
// kdpack-traversal-stats (which times them) and kdpack-count-instructions (which counts their
// instructions under callgrind), so that a speed and an instruction count measure the same
// calls. A form packs consecutive rays into its packets (the caller orders the rays, e.g. as
// pixel blocks); the packing is part of what it measures, as it is part of a caller's cost.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "callgrind_region.hpp"
#include "kdpack/kdpack.hpp"

namespace kdpack::cases {

/// Per ray: the closest hit (Hit{} on a miss), or 1 if occluded, else 0.
template <bool AnyHit>
using Results = std::conditional_t<AnyHit, std::vector<std::uint8_t>, std::vector<Hit>>;

template <bool AnyHit>
Results<AnyHit> trace_single(const Scene& scene, std::span<const Ray> rays,
                             TraversalStats* stats = nullptr) {
    Results<AnyHit> out(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if constexpr (AnyHit) {
            out[i] = scene.occluded(rays[i], {.stats = stats});
        } else {
            Ray ray = rays[i];
            scene.intersect(ray, out[i], {.stats = stats});
        }
    }
    return out;
}

/// Lane results of packet p (rays[base, base + n)) after its query.
template <bool AnyHit, int W>
void gather(const RayPacket<W>& p, const HitPacket<W>& h, std::size_t base, int n,
            Results<AnyHit>& out) {
    for (int i = 0; i < n; ++i) {
        if constexpr (AnyHit)
            out[base + i] = p.tfar[i] == -kInfinity;
        else
            out[base + i] = h.prim_id[i] == kInvalidPrim ? Hit{} : hit_at(p, h, i);
    }
}

/// Rays [base, base + W) of `rays` (fewer at the end) into `p` and `valid`; returns how many.
template <int W>
int pack(std::span<const Ray> rays, std::size_t base, RayPacket<W>& p, int* valid) {
    const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - base));
    for (int i = 0; i < W; ++i) {
        valid[i] = i < n ? -1 : 0;
        if (i < n) set_ray(p, i, rays[base + i]);
    }
    return n;
}

/// Packet queries on runs of W consecutive rays.
template <bool AnyHit, int W>
Results<AnyHit> trace_packets(const Scene& scene, std::span<const Ray> rays,
                              TraversalStats* stats = nullptr) {
    Results<AnyHit> out(rays.size());
    RayPacket<W> p;
    HitPacket<W> h;
    int valid[W];
    for (std::size_t base = 0; base < rays.size(); base += W) {
        const int n = pack<W>(rays, base, p, valid);
        if constexpr (AnyHit) {
            scene.occluded(p, valid, {.stats = stats});
        } else {
            clear_hits(h);
            scene.intersect(p, h, valid, {.stats = stats});
        }
        gather<AnyHit>(p, h, base, n, out);
    }
    return out;
}

/// The group query on runs of kGroupRays consecutive rays (kGroupRays / W packets of W).
template <bool AnyHit, int W>
Results<AnyHit> trace_groups(const Scene& scene, std::span<const Ray> rays,
                             TraversalStats* stats = nullptr) {
    constexpr std::size_t kPackets = kGroupRays / W;
    Results<AnyHit> out(rays.size());
    std::vector<RayPacket<W>> p(kPackets);
    std::vector<HitPacket<W>> h(kPackets);
    std::vector<int> valid(kGroupRays);
    for (std::size_t base = 0; base < rays.size(); base += kGroupRays) {
        int lanes[kPackets];
        for (std::size_t m = 0; m < kPackets; ++m) {
            const std::size_t first = std::min(base + m * W, rays.size());
            lanes[m] = pack<W>(rays, first, p[m], &valid[m * W]);
            clear_hits(h[m]);
        }
        if constexpr (AnyHit)
            scene.occluded<W>(std::span(p), valid, {.stats = stats});
        else
            scene.intersect<W>(std::span(p), std::span(h), valid, {.stats = stats});
        for (std::size_t m = 0; m < kPackets; ++m)
            gather<AnyHit>(p[m], h[m], base + m * W, lanes[m], out);
    }
    return out;
}

template <bool AnyHit>
Results<AnyHit> trace_stream(const Scene& scene, std::span<const Ray> rays,
                             TraversalStats* stats = nullptr) {
    Results<AnyHit> out(rays.size());
    if constexpr (AnyHit)
        scene.occluded(rays, out, {.stats = stats});
    else
        scene.intersect(rays, out, {.stats = stats});
    return out;
}

/// Rays whose result differs: hit/miss or t (closest hit), the flag (occlusion).
inline std::size_t mismatches(const Results<false>& a, const Results<false>& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        n += a[i].valid() != b[i].valid() || (a[i].valid() && a[i].t != b[i].t);
    return n;
}
inline std::size_t mismatches(const Results<true>& a, const Results<true>& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        n += a[i] != b[i];
    return n;
}

/// A query form by name ("single", "packet16", ...).
template <bool AnyHit>
struct QueryForm {
    const char* name;
    Results<AnyHit> (*trace)(const Scene&, std::span<const Ray>, TraversalStats*);
};

/// Counts `form` on `rays` as the callgrind region "traversal/<form>/<closest|occluded>"
/// (count_case, per ray), after one uncounted run checked against the single-ray traversal,
/// which also pays the first-call costs (lazy binding, the stream's thread-local scratch).
/// Returns the rays that disagreed; nothing is counted then.
template <bool AnyHit>
std::size_t count_form(const Scene& scene, const QueryForm<AnyHit>& form,
                       std::span<const Ray> rays) {
    const std::size_t bad =
        mismatches(form.trace(scene, rays, nullptr), trace_single<AnyHit>(scene, rays));
    if (bad != 0) return bad;
    const std::string name =
        std::string("traversal/") + form.name + (AnyHit ? "/occluded" : "/closest");
    count_case(name, rays.size(), "ray", [&] { form.trace(scene, rays, nullptr); });
    return 0;
}

} // namespace kdpack::cases
