// Fan-splitting of polygons shared by the readers (internal to kdpack::tools).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

/// Appends the polygon with corner indices `corners` as the triangle fan (0, i, i+1), the
/// convention ../shared/scenes/ply was converted with. Polygons with fewer than 3 corners
/// (points, lines) carry no surface and are skipped. Throws kdpack::Error(io) on an index
/// outside [0, vertex_count).
template <class Index>
void append_fan(std::vector<std::uint32_t>& indices, std::span<const Index> corners,
                std::size_t vertex_count, const std::string& what) {
    for (const Index c : corners) {
        bool negative = false;
        if constexpr (std::is_signed_v<Index>) negative = c < 0;
        if (negative || static_cast<std::uint64_t>(c) >= vertex_count)
            throw Error(ErrorCode::io, what + ": vertex index " + std::to_string(c) +
                                           " out of range (" + std::to_string(vertex_count) +
                                           " vertices)");
    }
    for (std::size_t i = 2; i < corners.size(); ++i) {
        indices.push_back(static_cast<std::uint32_t>(corners[0]));
        indices.push_back(static_cast<std::uint32_t>(corners[i - 1]));
        indices.push_back(static_cast<std::uint32_t>(corners[i]));
    }
}

} // namespace kdpack::tools::detail
