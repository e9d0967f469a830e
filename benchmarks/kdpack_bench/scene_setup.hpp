// The scene of a run: its triangles (a file or the built-in procedural scene) and the view of
// the primary rays (the scene's entry in the tools layer's view table, or --camera).
#pragma once

#include <string>

#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/progress.hpp"
#include "options.hpp"

namespace kdpack::bench {

struct BenchScene {
    tools::Mesh mesh;
    std::string name; ///< file stem ("conference") or the procedural scene's name
    Box3 bounds;
    double diagonal = 0.0; ///< length of the bounds' diagonal
    tools::View view;      ///< camera of the primary rays
    std::string view_text; ///< tools::describe(view)
};

/// Loads options.scene (or makes the default scene) and picks its view. Throws kdpack::Error
/// for an unreadable mesh or a malformed --camera (the latter before loading anything).
BenchScene setup_scene(const Options& options, const tools::Progress& progress);

} // namespace kdpack::bench
