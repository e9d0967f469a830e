// Packet ray-box test: the SIMD form of kdpack::intersect(const Box3&, const Ray&, Vec3) in
// kdpack/slab.hpp (Kay & Kajiya slabs with Williams et al.'s IEEE-infinity handling), bit for
// bit: inv = 1/D with IEEE infinities, a NaN slab parameter (0 * inf: the ray runs inside a
// boundary plane) imposes no constraint, enter = max(tmin, nears), exit = min(tmax, fars)
// with std::max/std::min's NaN rule, and a lane hits iff enter <= exit with a finite t in it.
// Used by packet traversal; same contract as every convex primitive: interval + lane mask.
#pragma once

#include <cfloat>

#include "kdpack/box.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"

namespace kdpack::simd {

/// The lanes of `lanes` whose ray meets `box` within [tmin, tmax]; enter/exit receive the
/// interval in those lanes and Interval{} = [+inf, -inf] elsewhere, as the scalar test returns.
template <class Arch>
[[gnu::always_inline]] inline Mask<Arch> intersect_box(const RayPacket<Arch>& rays,
                                                       Mask<Arch> lanes, const Box3& box,
                                                       Floats<Arch>& enter, Floats<Arch>& exit) {
    using F = Floats<Arch>;
    const F inf(kInfinity), minus_inf(-kInfinity);
    enter = inf;
    exit = minus_inf;
    if (box.empty()) return no_lanes<Arch>();
    // Scalar preconditions: finite origin, and inv_dir neither NaN nor 0 (D finite).
    for (int a = 0; a < 3; ++a)
        narrow(lanes, (xsimd::abs(rays.org[a]) <= F(FLT_MAX)) &
                          (rays.inv_dir[a] == rays.inv_dir[a]) & (rays.inv_dir[a] != F(0.0f)));
    if (xsimd::none(lanes)) return lanes;

    F e = rays.tmin, x = rays.tmax;
    for (int a = 0; a < 3; ++a) {
        const F t1 = (F(box.lo[a]) - rays.org[a]) * rays.inv_dir[a];
        const F t2 = (F(box.hi[a]) - rays.org[a]) * rays.inv_dir[a];
        // A NaN parameter leaves the range as it is: std::max(e, -inf) == e and
        // std::min(x, +inf) == x for every e, x (NaN included), so -inf/+inf stand in.
        const Mask<Arch> in_plane = xsimd::isnan(t1) | xsimd::isnan(t2);
        e = std_max(e, xsimd::select(in_plane, minus_inf, std_min(t1, t2)));
        x = std_min(x, xsimd::select(in_plane, inf, std_max(t1, t2)));
        // e only grows and x only shrinks (NaN sticks), so a lane lost here stays lost.
        narrow(lanes, e <= x);
        if (xsimd::none(lanes)) return lanes;
    }
    narrow(lanes, (e < inf) & (x > minus_inf));
    enter = xsimd::select(lanes, e, inf);
    exit = xsimd::select(lanes, x, minus_inf);
    return lanes;
}

} // namespace kdpack::simd
