// Packet ray-sphere test: the SIMD form of kdpack::intersect(const Sphere&, const Ray&) in
// kdpack/sphere.hpp (Haines, Guenther, Akenine-Moeller, "Precision Improvements for Ray/Sphere
// Intersection", Ray Tracing Gems 2019), operation for operation, so that with
// -ffp-contract=off on both sides the intervals are bit-identical.
#pragma once

#include <cfloat>

#include "kdpack/sphere.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"

namespace kdpack::simd {

/// The lanes of `lanes` whose ray meets `sphere` within [tmin, tmax]; enter/exit receive the
/// interval there and Interval{} = [+inf, -inf] elsewhere (including every defined miss of
/// the scalar test: non-finite input, |D|^2 < FLT_MIN, no real root, overflowing roots).
template <class Arch>
[[gnu::always_inline]] inline Mask<Arch> intersect_sphere(const RayPacket<Arch>& rays,
                                                          Mask<Arch> lanes, const Sphere& sphere,
                                                          Floats<Arch>& enter, Floats<Arch>& exit) {
    using F = Floats<Arch>;
    const F inf(kInfinity), minus_inf(-kInfinity), max_finite(FLT_MAX);
    enter = inf;
    exit = minus_inf;
    if (!is_finite(sphere.center) || !is_finite(sphere.radius) || !(sphere.radius > 0.0f))
        return no_lanes<Arch>();
    for (int a = 0; a < 3; ++a)
        narrow(lanes,
               (xsimd::abs(rays.org[a]) <= max_finite) & (xsimd::abs(rays.dir[a]) <= max_finite));
    const F* d = rays.dir;
    const F a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    narrow(lanes, a >= F(FLT_MIN));
    if (xsimd::none(lanes)) return lanes;

    const F f[3] = {rays.org[0] - F(sphere.center.x), rays.org[1] - F(sphere.center.y),
                    rays.org[2] - F(sphere.center.z)};
    const F half_b = (f[0] * d[0] + f[1] * d[1]) + f[2] * d[2];
    const F r2(sphere.radius * sphere.radius);
    const F s = half_b / a;
    const F offset[3] = {f[0] - d[0] * s, f[1] - d[1] * s, f[2] - d[2] * s};
    const F disc =
        a * (r2 - ((offset[0] * offset[0] + offset[1] * offset[1]) + offset[2] * offset[2]));
    narrow(lanes, disc >= F(0.0f));
    if (xsimd::none(lanes)) return lanes;

    const F q = -(half_b + xsimd::copysign(xsimd::sqrt(disc), half_b));
    const F c = ((f[0] * f[0] + f[1] * f[1]) + f[2] * f[2]) - r2;
    const F t0 = q / a;
    const F t1 = xsimd::select(q != F(0.0f), c / q, t0);
    const Mask<Arch> swap = t0 > t1;
    const F lo = xsimd::select(swap, t1, t0), hi = xsimd::select(swap, t0, t1);
    narrow(lanes, (xsimd::abs(lo) <= max_finite) & (xsimd::abs(hi) <= max_finite));
    // Selects, as in the scalar code, so a NaN tmin/tmax makes the interval empty.
    const F e = xsimd::select(lo > rays.tmin, lo, rays.tmin);
    const F x = xsimd::select(hi < rays.tmax, hi, rays.tmax);
    narrow(lanes, e <= x);
    enter = xsimd::select(lanes, e, inf);
    exit = xsimd::select(lanes, x, minus_inf);
    return lanes;
}

} // namespace kdpack::simd
