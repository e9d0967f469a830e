// The OFF reader of load_mesh() (internal to kdpack::tools).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools::detail {

/// Parses an ASCII OFF file (keywords OFF, COFF, NOFF, CNOFF, STOFF, ...: extra per-vertex
/// and per-face values are skipped; 4OFF/nOFF and binary OFF are rejected). Declared counts
/// are checked against the file's size before they size an allocation, so a truncated file
/// or a lying header is always an error.
Mesh read_off(std::span<const unsigned char> bytes, const std::string& what);

/// The most bytes an OFF file whose keyword and counts are in `head` can have: the counts
/// times the longest vertex and face lines allowed (1 KiB, 64 KiB). Throws kdpack::Error(io)
/// when `head` does not start an OFF file.
std::size_t off_content_bound(std::span<const unsigned char> head, const std::string& what);

} // namespace kdpack::tools::detail
