// A std::vector whose storage is 64-byte aligned (one cache line, one AVX-512 register): the
// container of every SoA/AoSoA array in kdpack (triangle blocks, kd-tree nodes).
//
// Its own allocator rather than xsimd's: xsimd's default alignment depends on the flags of the
// translation unit that instantiates it (which differ between the per-ISA TUs), and a public
// header without xsimd keeps xsimd out of the installed API.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace kdpack {

/// Byte alignment of every SoA/AoSoA array in kdpack.
inline constexpr std::size_t kSimdAlignment = 64;

/// A std::allocator with `Alignment`-byte aligned storage (C++17 aligned operator new).
template <class T, std::size_t Alignment = kSimdAlignment>
struct AlignedAllocator {
    static_assert(Alignment >= alignof(T) && (Alignment & (Alignment - 1)) == 0);
    using value_type = T;
    template <class U>
    struct rebind {
        using other = AlignedAllocator<U, Alignment>;
    };

    AlignedAllocator() noexcept = default;
    template <class U>
    AlignedAllocator(const AlignedAllocator<U, Alignment>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{Alignment}));
    }
    void deallocate(T* p, std::size_t) noexcept {
        ::operator delete (p, std::align_val_t{Alignment});
    }
    template <class U>
    bool operator==(const AlignedAllocator<U, Alignment>&) const noexcept {
        return true;
    }
};

/// std::vector with 64-byte aligned storage.
template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

} // namespace kdpack
