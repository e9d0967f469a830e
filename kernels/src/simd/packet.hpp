// Ray and hit packets in registers: one xsimd batch per component, W = batch<float, Arch>::size
// lanes (SSE4.2: 4, AVX2: 8, AVX-512: 16), loaded from and stored to the Embree-layout memory
// packets of kdpack/packet.hpp.
//
// Include only from a translation unit compiled with Arch's flags (kdpack_isa_sources), as
// for every header under kdpack/simd/ that names an arch: xsimd static-asserts otherwise.
#pragma once

#include <cstdint>

#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "simd/shims.hpp"

namespace kdpack::simd {

/// W rays as SoA batches. inv_dir = 1 / dir in IEEE arithmetic (a zero component gives
/// +-inf, as the scalar slab test expects); `active` marks the lanes that hold real rays;
/// `mask` is the rays' Embree mask bits (read only by the masked scene traversal).
template <class Arch>
struct RayPacket {
    static constexpr int width = kWidthOf<Arch>;
    Floats<Arch> org[3], dir[3], inv_dir[3];
    Floats<Arch> tmin, tmax;
    Mask<Arch> active;
    Ints<Arch> mask;
};

/// W closest hits: t (+inf: none yet), u = beta, v = gamma, prim (kInvalidPrim bit pattern
/// as int32 -1 for none). prim is int32 because xsimd 8.1 converts float masks to int32 masks
/// (bool_cast) but not to uint32 ones; the bits are the uint32 ids, blended with select_bits.
template <class Arch>
struct HitPacket {
    Floats<Arch> t, u, v;
    Ints<Arch> prim;

    /// No hit in any lane.
    static HitPacket none() {
        return {Floats<Arch>(kInfinity), Floats<Arch>(0.0f), Floats<Arch>(0.0f),
                Ints<Arch>(static_cast<std::int32_t>(kInvalidPrim))};
    }
    /// Takes (t, u, v, prim) in the lanes of `lanes`.
    void update(const Mask<Arch>& lanes, const Floats<Arch>& new_t, const Floats<Arch>& new_u,
                const Floats<Arch>& new_v, const Ints<Arch>& new_prim) {
        t = xsimd::select(lanes, new_t, t);
        u = xsimd::select(lanes, new_u, u);
        v = xsimd::select(lanes, new_v, v);
        prim = select_bits(lanes, new_prim, prim);
    }
};

// Memory packets are read and written with unaligned moves: a packet at any address works
// (a RayPacket<8> from malloc is 16-byte aligned, not 32), and on aligned data an unaligned
// move costs the same as an aligned one on every CPU that runs these ISAs (docs/api.md,
// "Packets").
namespace detail {

template <class Arch>
inline Floats<Arch> load_lanes(const float* row, int first) {
    return Floats<Arch>::load_unaligned(row + first);
}
template <class Arch>
inline Ints<Arch> load_lanes(const std::uint32_t* row, int first) {
    // int32 and uint32 may alias each other; the bits are kept.
    return Ints<Arch>::load_unaligned(reinterpret_cast<const std::int32_t*>(row) + first);
}
template <class Arch>
inline void store_lanes(float* row, int first, const Mask<Arch>& lanes, const Floats<Arch>& x) {
    xsimd::select(lanes, x, load_lanes<Arch>(row, first)).store_unaligned(row + first);
}
template <class Arch>
inline void store_lanes(std::uint32_t* row, int first, const Mask<Arch>& lanes,
                        const Ints<Arch>& x) {
    select_bits(lanes, x, load_lanes<Arch>(row, first))
        .store_unaligned(reinterpret_cast<std::int32_t*>(row) + first);
}

} // namespace detail

/// Lanes [first, first + width) of a memory packet (first a multiple of the arch width). Bit `first
/// + i` of `active_lanes` activates register lane i.
template <class Arch, int W>
inline RayPacket<Arch> load_rays(const kdpack::RayPacket<W>& rays, std::uint32_t active_lanes,
                                 int first = 0) {
    static_assert(W % kWidthOf<Arch> == 0, "the memory packet must be a multiple of the arch");
    RayPacket<Arch> r;
    r.org[0] = detail::load_lanes<Arch>(rays.org_x, first);
    r.org[1] = detail::load_lanes<Arch>(rays.org_y, first);
    r.org[2] = detail::load_lanes<Arch>(rays.org_z, first);
    r.dir[0] = detail::load_lanes<Arch>(rays.dir_x, first);
    r.dir[1] = detail::load_lanes<Arch>(rays.dir_y, first);
    r.dir[2] = detail::load_lanes<Arch>(rays.dir_z, first);
    for (int a = 0; a < 3; ++a)
        r.inv_dir[a] = Floats<Arch>(1.0f) / r.dir[a];
    r.tmin = detail::load_lanes<Arch>(rays.tnear, first);
    r.tmax = detail::load_lanes<Arch>(rays.tfar, first);
    r.active = from_bitmask<Arch>(active_lanes >> first);
    r.mask = detail::load_lanes<Arch>(rays.mask, first);
    return r;
}

/// The current closest hits of lanes [first, first + width): t = tfar where prim_id is valid,
/// +inf where it is kInvalidPrim (the same rule as kdpack::hit_at).
template <class Arch, int W>
inline HitPacket<Arch> load_hits(const kdpack::RayPacket<W>& rays, const kdpack::HitPacket<W>& hits,
                                 int first = 0) {
    static_assert(W % kWidthOf<Arch> == 0, "the memory packet must be a multiple of the arch");
    HitPacket<Arch> h;
    h.prim = detail::load_lanes<Arch>(hits.prim_id, first);
    const Mask<Arch> valid =
        xsimd::bool_cast(h.prim != Ints<Arch>(static_cast<std::int32_t>(kInvalidPrim)));
    h.t = xsimd::select(valid, detail::load_lanes<Arch>(rays.tfar, first), Floats<Arch>(kInfinity));
    h.u = detail::load_lanes<Arch>(hits.u, first);
    h.v = detail::load_lanes<Arch>(hits.v, first);
    return h;
}

/// Writes the hits of the lanes in `lanes` the Embree way: t into tfar, u, v, prim_id,
/// geom_id = 0, inst_id = kInvalidPrim. Other lanes are left as they are.
template <class Arch, int W>
inline void store_hits(const HitPacket<Arch>& h, const Mask<Arch>& lanes,
                       kdpack::RayPacket<W>& rays, kdpack::HitPacket<W>& hits, int first = 0) {
    static_assert(W % kWidthOf<Arch> == 0, "the memory packet must be a multiple of the arch");
    detail::store_lanes<Arch>(rays.tfar, first, lanes, h.t);
    detail::store_lanes<Arch>(hits.u, first, lanes, h.u);
    detail::store_lanes<Arch>(hits.v, first, lanes, h.v);
    detail::store_lanes<Arch>(hits.prim_id, first, lanes, h.prim);
    detail::store_lanes<Arch>(hits.geom_id, first, lanes, Ints<Arch>(0));
    detail::store_lanes<Arch>(hits.inst_id, first, lanes,
                              Ints<Arch>(static_cast<std::int32_t>(kInvalidPrim)));
}

/// Writes `enter`/`exit` of all lanes [first, first + width) of an interval packet.
template <class Arch, int W>
inline void store_intervals(const Floats<Arch>& enter, const Floats<Arch>& exit,
                            kdpack::IntervalPacket<W>& out, int first = 0) {
    enter.store_unaligned(out.enter + first);
    exit.store_unaligned(out.exit + first);
}

} // namespace kdpack::simd
