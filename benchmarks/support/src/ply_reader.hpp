// The PLY reader of load_mesh() (internal to kdpack::support).
#pragma once

#include <span>
#include <string>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools::detail {

/// Parses a PLY file (ascii, binary_little_endian or binary_big_endian) from memory: the
/// x, y, z properties of element "vertex" and the index list of element "face"
/// ("vertex_indices" or "vertex_index"); other properties and elements are skipped. Every
/// declared count is checked against the data, so a truncated file is always an error.
Mesh read_ply(std::span<const unsigned char> bytes, const std::string& what);

} // namespace kdpack::tools::detail
