// The assimp back end of load_mesh() (internal to kdpack::tools).
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools::detail {

/// Imports the file at `path` (so that a .gltf file's external buffers resolve).
Mesh assimp_import_file(const std::filesystem::path& path, const std::string& what);

/// Imports an in-memory file; `hint` is its format's extension without the dot ("ply").
Mesh assimp_import_memory(std::span<const unsigned char> bytes, const std::string& hint,
                          const std::string& what);

} // namespace kdpack::tools::detail
