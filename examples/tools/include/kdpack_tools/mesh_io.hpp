// Triangle meshes loaded from files, for tools, benchmarks and tests (never the core library).
//
// load_mesh() reads OBJ, PLY (ascii and binary), OFF, glTF/GLB and the gzip'd version of each
// (`name.ply.gz`, ...). Everything is turned into one flat, indexed triangle list: polygons are
// triangulated, every mesh of a multi-mesh file is appended with its node transform applied,
// and vertex and triangle order are kept (no vertex welding), so triangle counts match the
// table in ../shared/scenes/README.md. Any problem with a file -- missing, empty, truncated,
// malformed, binary garbage, indices out of range, no triangles, a gzip stream inflating past
// what its header declares -- is reported as kdpack::Error(ErrorCode::io) whose message starts
// with the path. Memory is bounded by what the file holds: every count read from a file is
// checked against the bytes left before it sizes an allocation, and content beyond
// LoadOptions::max_bytes, or an allocation that fails, is Error(ErrorCode::out_of_memory)
// naming the file and the bytes. See docs/scenes.md and docs/robustness.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/mesh.hpp"

namespace kdpack::tools {

/// An owning indexed triangle mesh: x,y,z floats per vertex and 3 vertex indices per triangle.
struct Mesh {
    std::string name;                   ///< file stem ("bunny") or procedural generator name
    std::vector<float> positions;       ///< 3 floats per vertex
    std::vector<std::uint32_t> indices; ///< 3 indices per triangle

    /// A non-owning view for builders; valid while the mesh lives and is not resized.
    MeshView view() const { return {positions, indices}; }
    /// Bounds of all vertices (non-finite coordinates are ignored); empty for an empty mesh.
    Box3 bounds() const;
    std::size_t triangle_count() const { return indices.size() / 3; }
    std::size_t vertex_count() const { return positions.size() / 3; }
};

struct LoadOptions {
    /// The most bytes of content (after decompression) a load may hold. A larger file, or a
    /// gzip stream inflating past it, is Error(out_of_memory) before more is read or
    /// inflated. 2 GiB: 7 times the binary PLY (300 MB) of the 16 million triangles that a
    /// kd-tree build on a 24 GB machine accepts, room for its ASCII form too; the largest
    /// shared scene (dragon) is 17 MB.
    std::size_t max_bytes = std::size_t{2} << 30;
};

/// Loads a triangle mesh from `path` (format chosen by extension: .obj .ply .off .gltf .glb,
/// each optionally followed by .gz). Throws kdpack::Error: ErrorCode::io for a bad or missing
/// file, ErrorCode::out_of_memory past options.max_bytes or when an allocation fails.
Mesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

/// One line with the name, triangle and vertex counts and the bounds, for logs and tools.
std::string describe(const Mesh& mesh);

/// The path of a shared benchmark mesh such as "bunny.ply.gz": looked up in $KDPACK_SCENES_DIR
/// (set by ctest), then in <source dir>/../shared/scenes/ply. nullopt when neither holds it,
/// so that tests can GTEST_SKIP with a visible reason.
std::optional<std::filesystem::path> shared_scene(std::string_view file_name);

} // namespace kdpack::tools
