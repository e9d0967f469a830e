// The ISA registry, C++ half: for every SIMD ISA with a build, the xsimd arch its kernels and
// traversal are instantiated for and its float width. This is the one place that maps an
// Isa to an xsimd arch. The other half, each ISA's compile flags and the loop that builds
// one translation unit per ISA from a template, is cmake/KdpackIsa.cmake; kernels/src/isa.cpp
// detects at run time which of them this CPU and OS can run.
//
// Naming an arch type is fine in any translation unit; instantiating xsimd::batch for it is
// not (xsimd static-asserts unless the TU is compiled with the ISA's flags), so code that uses
// Arch lives in the per-ISA TUs only.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kdpack/isa.hpp"

namespace kdpack::simd {

template <Isa I>
struct IsaTraits;

template <>
struct IsaTraits<Isa::sse4> {
    using Arch = xsimd::sse4_2;
    static constexpr int kWidth = 4;
};

template <>
struct IsaTraits<Isa::avx2> {
    /// fma3<avx2>, not plain avx2: only this arch's fma() is fused (../shared/STYLE.md,
    /// "xsimd 8.1").
    using Arch = xsimd::fma3<xsimd::avx2>;
    static constexpr int kWidth = 8;
};

template <>
struct IsaTraits<Isa::avx512> {
    /// avx512bw: xsimd 8.1's AVX-512 arch with the 32-bit integer compares the masks need.
    using Arch = xsimd::avx512bw;
    static constexpr int kWidth = 16;
};

/// The SIMD ISA with W float lanes (W = 4, 8, 16).
template <int W>
constexpr Isa isa_of_width() {
    static_assert(W == 4 || W == 8 || W == 16, "SIMD widths are 4, 8 and 16");
    if constexpr (W == IsaTraits<Isa::sse4>::kWidth)
        return Isa::sse4;
    else if constexpr (W == IsaTraits<Isa::avx2>::kWidth)
        return Isa::avx2;
    else
        return Isa::avx512;
}

} // namespace kdpack::simd
