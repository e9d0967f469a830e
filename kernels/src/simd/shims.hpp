// The few things xsimd 8.1 lacks, in one place (../shared/STYLE.md, "xsimd 8.1 - things that
// bite").
//
//   - batch_bool <-> lane bitmask: 8.1 has no batch_bool::mask() / from_mask(); SSE and AVX
//     use movemask on the underlying register, AVX-512 masks already are bitmasks (kmask).
//   - narrow(m, c): `m &= c` on batch_bool does not compile in 8.1, so it is `m = m & c`.
//   - and_not(m, c) = m & ~c: xsimd 8.1's bitwise_andnot on batch_bool means ~m & c on
//     SSE/AVX (andnps) but m & ~c on AVX-512, so it is not used.
//   - reduce_min / reduce_max: 8.1 only has hadd (the horizontal sum).
//   - std_min / std_max: xsimd::min/max map to minps/maxps, which return their *second*
//     operand when the lanes are unordered (NaN); these keep std::min/std::max's rule
//     (return the first argument unless the second is strictly smaller/larger), so packet
//     kernels reproduce scalar code that uses std::min/std::max bit for bit.
//   - no_lanes(): batch_bool(false) on AVX-512 goes through an out-of-line constructor.
//   - select_bits(m, a, b): an int32 select blended as float bits. xsimd 8.1's integer select
//     for avx512bw calls _mm512_mask_blend_epi8/16, which GCC 12 defines as casting macros
//     when not optimizing, so it does not compile in Debug builds.
// xsimd::any, xsimd::none and xsimd::all exist in 8.1 and are used directly.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include <xsimd/xsimd.hpp>

namespace kdpack::simd {

template <class Arch>
using Floats = xsimd::batch<float, Arch>;
template <class Arch>
using Ints = xsimd::batch<std::int32_t, Arch>;
template <class Arch>
using Mask = xsimd::batch_bool<float, Arch>;

/// Number of float lanes of `Arch`.
template <class Arch>
inline constexpr int kWidthOf = static_cast<int>(Floats<Arch>::size);

// xsimd only declares the intrinsics of the ISAs the translation unit is compiled for, so the
// per-arch branches below are also guarded by xsimd's XSIMD_WITH_* configuration macros.

/// Bit i set iff lane i of `m` is true.
template <class Arch>
inline std::uint32_t to_bitmask(const Mask<Arch>& m) {
#if XSIMD_WITH_AVX512F
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
        return static_cast<std::uint32_t>(static_cast<__mmask16>(m));
    else
#endif
#if XSIMD_WITH_AVX
        if constexpr (std::is_base_of_v<xsimd::avx, Arch>)
        return static_cast<std::uint32_t>(_mm256_movemask_ps(static_cast<__m256>(m)));
    else
#endif
    {
        static_assert(std::is_base_of_v<xsimd::sse2, Arch>, "no bitmask shim for this arch");
        return static_cast<std::uint32_t>(_mm_movemask_ps(static_cast<__m128>(m)));
    }
}

/// Lane i true iff bit i of `bits` is set (higher bits are ignored).
template <class Arch>
inline Mask<Arch> from_bitmask(std::uint32_t bits) {
#if XSIMD_WITH_AVX512F
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
        return Mask<Arch>(static_cast<__mmask16>(bits));
    else
#endif
    {
        // Lane i tests bit i: broadcast the bits, AND with 1 << i, compare with zero.
        alignas(64) static constexpr std::int32_t kLaneBit[16] = {
            1 << 0, 1 << 1, 1 << 2,  1 << 3,  1 << 4,  1 << 5,  1 << 6,  1 << 7,
            1 << 8, 1 << 9, 1 << 10, 1 << 11, 1 << 12, 1 << 13, 1 << 14, 1 << 15};
        const Ints<Arch> lane_bit = Ints<Arch>::load_aligned(kLaneBit);
        const Ints<Arch> set = Ints<Arch>(static_cast<std::int32_t>(bits)) & lane_bit;
        return xsimd::bool_cast(set != Ints<Arch>(0));
    }
}

/// A mask with no lane set. xsimd 8.1 builds batch_bool<float, avx512>(false) through a
/// variadic make_register that GCC 12 leaves out of line in the packet traversal (a call in
/// its inner loop, found by the vectorization guard); a zero kmask needs no call.
template <class Arch>
inline Mask<Arch> no_lanes() {
#if XSIMD_WITH_AVX512F
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
        return Mask<Arch>(static_cast<__mmask16>(0));
    else
#endif
        return Mask<Arch>(false);
}

/// The bitmask of the first `count` lanes of a width-W packet (count in 0..W).
constexpr std::uint32_t first_lanes(int count) {
    return count >= 32 ? ~0u : (1u << count) - 1u;
}

/// m = m & c (batch_bool's `&=` does not compile in xsimd 8.1).
template <class Arch>
inline void narrow(Mask<Arch>& m, const Mask<Arch>& c) {
    m = m & c;
}

/// m & ~c: the lanes of m that are not in c.
template <class Arch>
inline Mask<Arch> and_not(const Mask<Arch>& m, const Mask<Arch>& c) {
    return m & ~c;
}

/// Lane by lane m ? a : b for int32 lanes, bit-exact (a blend never alters float bits).
template <class Arch>
inline Ints<Arch> select_bits(const Mask<Arch>& m, const Ints<Arch>& a, const Ints<Arch>& b) {
    const Floats<Arch> blended = xsimd::select(m, xsimd::bitwise_cast<Floats<Arch>>(a),
                                               xsimd::bitwise_cast<Floats<Arch>>(b));
    return xsimd::bitwise_cast<Ints<Arch>>(blended);
}

/// std::min(a, b) lane by lane: b if b < a, else a (so a NaN in `a` is kept).
template <class Arch>
inline Floats<Arch> std_min(const Floats<Arch>& a, const Floats<Arch>& b) {
    return xsimd::min(b, a); // minps(x, y) = x < y ? x : y
}

/// std::max(a, b) lane by lane: b if a < b, else a (so a NaN in `a` is kept).
template <class Arch>
inline Floats<Arch> std_max(const Floats<Arch>& a, const Floats<Arch>& b) {
    return xsimd::max(b, a); // maxps(x, y) = x > y ? x : y
}

/// Smallest lane of x (NaN lanes ignored unless all are NaN; +inf for an all-NaN batch).
/// Not a hot-loop operation: it goes through memory.
template <class Arch>
inline float reduce_min(const Floats<Arch>& x) {
    alignas(64) float lanes[kWidthOf<Arch>];
    x.store_aligned(lanes);
    float m = std::numeric_limits<float>::infinity();
    for (float v : lanes)
        m = v < m ? v : m;
    return m;
}

/// Largest lane of x (NaN lanes ignored unless all are NaN; -inf for an all-NaN batch).
template <class Arch>
inline float reduce_max(const Floats<Arch>& x) {
    alignas(64) float lanes[kWidthOf<Arch>];
    x.store_aligned(lanes);
    float m = -std::numeric_limits<float>::infinity();
    for (float v : lanes)
        m = v > m ? v : m;
    return m;
}

} // namespace kdpack::simd
