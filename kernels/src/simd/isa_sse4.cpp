// SSE4.2 kernels (4 lanes): kernels/src/simd/entry_points.inc instantiated for xsimd::sse4_2.
// Compiled with kdpack_isa_sources(sse4), whose flags include -ffp-contract=off.
#include "kdpack/simd/kernels.hpp"
#include "kdpack/simd/slab_kernels.hpp"
#include "kdpack/simd/sphere_kernels.hpp"
#include "kdpack/simd/triangle_kernels.hpp"

namespace kdpack::simd::sse4 {

using Arch = xsimd::sse4_2;
inline constexpr Isa kIsa = Isa::sse4;

#include "entry_points.inc"

} // namespace kdpack::simd::sse4
