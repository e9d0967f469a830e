// The PLY reader of load_mesh() (internal to kdpack::tools).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools::detail {

/// Parses a PLY file (ascii, binary_little_endian or binary_big_endian) from memory: the
/// x, y, z properties of element "vertex" and the index list of element "face"
/// ("vertex_indices" or "vertex_index"); other properties and elements are skipped. Every
/// declared count is checked against the data (at the item's smallest size) before it sizes
/// an allocation, so a truncated file or a lying header is always an error.
Mesh read_ply(std::span<const unsigned char> bytes, const std::string& what);

/// The most bytes a PLY file whose header is in `head` can have: the header plus, per element,
/// its count times the largest item (binary: exact for scalars, lists at the longest length
/// their count type allows; ascii: 64 characters per value). Throws kdpack::Error(io) when
/// `head` holds no complete PLY header.
std::size_t ply_content_bound(std::span<const unsigned char> head, const std::string& what);

} // namespace kdpack::tools::detail
