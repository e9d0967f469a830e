// A non-owning view of an indexed triangle mesh, the input format of every builder.
//
// The layout is the one renderers and Embree already use: positions as x,y,z float triples
// and triangles as three uint32 vertex indices, so a caller's buffers can be passed as is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "kdpack/vec.hpp"

namespace kdpack {

struct MeshView {
    std::span<const float> positions;       ///< 3 floats (x, y, z) per vertex
    std::span<const std::uint32_t> indices; ///< 3 vertex indices per triangle

    std::size_t vertex_count() const { return positions.size() / 3; }
    std::size_t triangle_count() const { return indices.size() / 3; }
    /// Vertex v as a point (no bounds check; validate the mesh first).
    Point3 vertex(std::uint32_t v) const {
        return {positions[3 * std::size_t{v}], positions[3 * std::size_t{v} + 1],
                positions[3 * std::size_t{v} + 2]};
    }
    /// Corner `corner` (0..2) of triangle `tri` (no bounds check).
    Point3 corner(std::size_t tri, int corner) const { return vertex(indices[3 * tri + corner]); }
};

} // namespace kdpack
