// A std::vector whose storage is 64-byte aligned (one cache line, one AVX-512 register).
//
// The alignment is given explicitly: xsimd's default alignment depends on the flags of the
// translation unit that instantiates the allocator, which differs between our per-ISA TUs.
#pragma once

#include <vector>

#include <xsimd/memory/xsimd_aligned_allocator.hpp>

namespace kdpack {

/// Byte alignment of every SoA/AoSoA array in kdpack.
inline constexpr std::size_t kSimdAlignment = 64;

/// std::vector with 64-byte aligned storage.
template <class T>
using AlignedVector = std::vector<T, xsimd::aligned_allocator<T, kSimdAlignment>>;

} // namespace kdpack
