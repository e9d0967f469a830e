// AVX-512 F/DQ/BW/VL kernels (16 lanes): kernels/src/simd/entry_points.inc instantiated for
// xsimd::avx512bw. Compiled with kdpack_isa_sources(avx512), whose flags include
// -ffp-contract=off.
#include "kdpack/simd/kernels.hpp"
#include "kdpack/simd/slab_kernels.hpp"
#include "kdpack/simd/sphere_kernels.hpp"
#include "kdpack/simd/triangle_kernels.hpp"

namespace kdpack::simd::avx512 {

using Arch = xsimd::avx512bw;
inline constexpr Isa kIsa = Isa::avx512;

#include "entry_points.inc"

} // namespace kdpack::simd::avx512
