// Where the kernel tables of kdpack/kernels.hpp come from: one per SIMD ISA, defined in the
// TU cmake/KdpackIsa.cmake generates for it (isa_kernels.cpp.in), and the scalar references
// at every width (scalar_kernels.cpp). No xsimd here: dispatch.cpp is a baseline TU.
#pragma once

#include "kdpack/kernels.hpp"

namespace kdpack::simd {

/// The table of the SIMD ISA with W float lanes (sse4: 4, avx2: 8, avx512: 16).
template <int W>
const KernelTable<W>& simd_kernel_table();
template <>
const KernelTable<4>& simd_kernel_table<4>();
template <>
const KernelTable<8>& simd_kernel_table<8>();
template <>
const KernelTable<16>& simd_kernel_table<16>();

/// The scalar references at width W (W = 4, 8, 16): each entry a loop over lanes.
template <int W>
const KernelTable<W>& scalar_kernel_table();

extern template const KernelTable<4>& scalar_kernel_table<4>();
extern template const KernelTable<8>& scalar_kernel_table<8>();
extern template const KernelTable<16>& scalar_kernel_table<16>();

} // namespace kdpack::simd
