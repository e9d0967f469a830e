// AVX2 + FMA kernels (8 lanes): kernels/src/simd/entry_points.inc instantiated for
// xsimd::fma3<xsimd::avx2>. Compiled with kdpack_isa_sources(avx2), whose flags include
// -ffp-contract=off.
#include "kdpack/simd/kernels.hpp"
#include "kdpack/simd/slab_kernels.hpp"
#include "kdpack/simd/sphere_kernels.hpp"
#include "kdpack/simd/triangle_kernels.hpp"

namespace kdpack::simd::avx2 {

using Arch = xsimd::fma3<xsimd::avx2>;
inline constexpr Isa kIsa = Isa::avx2;

#include "entry_points.inc"

} // namespace kdpack::simd::avx2
