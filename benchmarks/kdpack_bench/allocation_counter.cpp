#include "allocation_counter.hpp"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace kdpack::bench {
namespace {

// Counting is on only inside peak_heap_growth, so the timed builds pay nothing for it. The
// live bytes are those allocated minus those freed since counting started: a block allocated
// before and freed inside the window lowers them, as it lowers the heap.
std::atomic<bool> counting{false};
std::atomic<std::ptrdiff_t> live{0};
std::atomic<std::ptrdiff_t> peak{0};

void* counted(void* block) {
    if (block == nullptr || !counting.load(std::memory_order_relaxed)) return block;
    const auto size = static_cast<std::ptrdiff_t>(malloc_usable_size(block));
    const std::ptrdiff_t now = live.fetch_add(size) + size;
    std::ptrdiff_t seen = peak.load(std::memory_order_relaxed);
    while (now > seen && !peak.compare_exchange_weak(seen, now, std::memory_order_relaxed)) {
    }
    return block;
}

void uncounted(void* block) noexcept {
    if (block == nullptr) return;
    if (counting.load(std::memory_order_relaxed))
        live.fetch_sub(static_cast<std::ptrdiff_t>(malloc_usable_size(block)));
    std::free(block);
}

void* allocate(std::size_t size) {
    return counted(std::malloc(size == 0 ? 1 : size));
}

void* allocate_aligned(std::size_t size, std::align_val_t alignment) {
    const auto align = static_cast<std::size_t>(alignment);
    // aligned_alloc wants a multiple of the alignment.
    const std::size_t rounded = (size + align - 1) / align * align;
    return counted(std::aligned_alloc(align, rounded == 0 ? align : rounded));
}

} // namespace

void start_heap_count() {
    live.store(0);
    peak.store(0);
    counting.store(true);
}

std::size_t stop_heap_count() {
    counting.store(false);
    return static_cast<std::size_t>(std::max<std::ptrdiff_t>(peak.load(), 0));
}

} // namespace kdpack::bench

// The replaceable global allocation functions ([new.delete]): throwing forms throw
// std::bad_alloc, nothrow forms return nullptr, as the standard's own do.
void* operator new(std::size_t size) {
    if (void* p = kdpack::bench::allocate(size)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
    if (void* p = kdpack::bench::allocate_aligned(size, alignment)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
    return operator new(size, alignment);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    return kdpack::bench::allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
    return kdpack::bench::allocate(size);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
    return kdpack::bench::allocate_aligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
    return kdpack::bench::allocate_aligned(size, alignment);
}
void operator delete(void* p) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete(void* p, std::size_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
    kdpack::bench::uncounted(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
    kdpack::bench::uncounted(p);
}
