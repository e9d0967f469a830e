// Allocations sized by a file (internal to kdpack::tools): an allocation failure becomes a
// kdpack::Error that names the file and the bytes asked for, instead of a bare std::bad_alloc
// that says neither.
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

[[noreturn]] inline void throw_out_of_memory(const std::string& what, std::size_t bytes) {
    throw Error(ErrorCode::out_of_memory,
                what + ": out of memory: cannot allocate " + std::to_string(bytes) + " bytes");
}

/// v.resize(n), or v.reserve(n) when `reserve`, failing with Error(out_of_memory).
template <class Vector>
void checked_size(Vector& v, std::size_t n, const std::string& what, bool reserve = false) {
    constexpr std::size_t item = sizeof(typename Vector::value_type);
    const std::size_t bytes = n > std::numeric_limits<std::size_t>::max() / item
                                  ? std::numeric_limits<std::size_t>::max()
                                  : n * item;
    try {
        if (reserve)
            v.reserve(n);
        else
            v.resize(n);
    } catch (const std::bad_alloc&) {
        throw_out_of_memory(what, bytes);
    } catch (const std::length_error&) { // n beyond max_size(): no allocator could give it
        throw_out_of_memory(what, bytes);
    }
}

} // namespace kdpack::tools::detail
