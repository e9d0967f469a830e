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
    std::string name; ///< file stem ("conference") or the procedural scene's name, "+floor1e+06"
    Box3 bounds;      ///< of the scene without the --floor (its rays are the same)
    double diagonal = 0.0; ///< length of the bounds' diagonal
    tools::View view;      ///< camera of the primary rays
    std::string view_text; ///< tools::describe(view)
};

/// Loads options.scene (or makes the default scene), picks its view, then adds the --floor.
/// Throws kdpack::Error for an unreadable mesh or a malformed --camera (the latter before
/// loading anything).
BenchScene setup_scene(const Options& options, const tools::Progress& progress);

} // namespace kdpack::bench
