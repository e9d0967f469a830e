// The scene of a run: its geometries (the --scene files, or the built-in procedural scene) and
// the view of the primary rays (the scene's entry in the tools layer's view table, or --camera).
#pragma once

#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/progress.hpp"
#include "options.hpp"

namespace kdpack::bench {

struct BenchScene {
    /// Geometry g's triangles (geom_id g for both engines); the --floor is part of the last.
    std::vector<tools::Mesh> meshes;
    std::vector<std::string> paths; ///< the --scene file of each geometry ("" for the built-in)
    /// File stems joined by "+" ("conference", "bunny+teapot") or the procedural scene's name,
    /// then "+floor1e+06" with a --floor. The view table knows single scenes only: several
    /// geometries get the view that frames their union.
    std::string name;
    Box3 bounds;           ///< of all geometries without the --floor (its rays are the same)
    double diagonal = 0.0; ///< length of the bounds' diagonal
    tools::View view;      ///< camera of the primary rays
    std::string view_text; ///< tools::describe(view)

    /// Views of `meshes`, in geom_id order (valid while the scene lives).
    std::vector<SceneGeometry> geometries() const;
    std::size_t triangle_count() const;
};

/// Loads options.scenes (or makes the default scene), picks the view, then adds the --floor.
/// Throws kdpack::Error for an unreadable mesh or a malformed --camera (the latter before
/// loading anything).
BenchScene setup_scene(const Options& options, const tools::Progress& progress);

} // namespace kdpack::bench
