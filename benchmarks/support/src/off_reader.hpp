// The OFF reader of load_mesh() (internal to kdpack::support).
#pragma once

#include <span>
#include <string>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools::detail {

/// Parses an ASCII OFF file (keywords OFF, COFF, NOFF, CNOFF, STOFF, ...: extra per-vertex
/// and per-face values are skipped; 4OFF/nOFF and binary OFF are rejected). Declared counts
/// are checked, so a truncated file is always an error.
Mesh read_off(std::span<const unsigned char> bytes, const std::string& what);

} // namespace kdpack::tools::detail
