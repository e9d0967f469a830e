// The scene of a run: its triangles (a file or the built-in procedural scene) and the camera
// of the primary rays (the scene's entry in the view table, or --camera).
#pragma once

#include <string>

#include "interim_support.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "options.hpp"
#include "progress.hpp"

namespace kdpack::bench {

struct BenchScene {
    tools::Mesh mesh;
    std::string name; ///< file stem ("conference") or the procedural scene's name
    Box3 bounds;
    double diagonal = 0.0; ///< length of the bounds' diagonal
    interim::Camera camera;
    std::string view_text; ///< "eye (x, y, z) -> look-at (x, y, z), fov f"
};

/// Loads options.scene (or makes the default scene) and sets up its camera. Throws
/// kdpack::Error for an unreadable mesh and std::invalid_argument for a malformed --camera.
BenchScene setup_scene(const Options& options, const Progress& progress);

} // namespace kdpack::bench
