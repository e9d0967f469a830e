// The Isa::scalar row of the dispatch table: every kernel as a loop over lanes calling the
// scalar references (triangle_accel.hpp, slab.hpp, sphere.hpp). Private to kdpack_kernels.
#pragma once

#include "kdpack/simd/kernels.hpp"

namespace kdpack::simd::scalar {

/// The scalar references at width W (W = 4, 8, 16).
template <int W>
const Kernels<W>& table();

extern template const Kernels<4>& table<4>();
extern template const Kernels<8>& table<8>();
extern template const Kernels<16>& table<16>();

} // namespace kdpack::simd::scalar
