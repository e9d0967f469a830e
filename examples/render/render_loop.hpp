// The render loop: the image is cut into 16 x 16 pixel tiles spread over the threads
// (tools::parallel_for_tiles). Per tile and per sample: 16 primary packets of 4 x 4 pixels
// through TraceBackend::intersect, then the tile's primary hits go to the integrator of the
// shading mode (path_tracer.hpp or shading.hpp), which traces its rays as streams. A path
// traced image is tone-mapped at the end (tone_map.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "backend.hpp"
#include "image.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "options.hpp"
#include "path_tracer.hpp"
#include "shading.hpp"

namespace kdpack::render {

/// Everything a render needs besides the backend.
struct RenderJob {
    /// The geometries the backend traces, meshes[g] = geom_id g (AO shading reads them).
    std::span<const tools::Mesh> meshes;
    tools::View view; ///< camera (kdpack_tools/camera.hpp)
    ShadingMode mode = ShadingMode::path;
    PathSettings path;  ///< mode path
    float exposure = 1; ///< mode path: tone_map()'s exposure
    Lighting lighting;  ///< mode ao
    int width = 512;
    int height = 512;
    int spp = 1;
    int threads = 2;
    ImageKind kind = ImageKind::shaded; ///< shaded, normals or depth (steps: debug_views.hpp)
};

/// A hit's (geom_id, prim_id); both kInvalidPrim for the background.
struct PrimitiveId {
    std::uint32_t geom = kInvalidPrim;
    std::uint32_t prim = kInvalidPrim;
    friend bool operator==(const PrimitiveId&, const PrimitiveId&) = default;
};

/// What a render made, and what it cost.
struct RenderResult {
    Image image;
    /// The primary hit of every pixel's first sample, to tell why two backends' images differ.
    std::vector<PrimitiveId> primary_hits;
    std::uint64_t primary_rays = 0;
    std::uint64_t secondary_rays = 0; ///< shadow, AO and bounce rays
    double seconds = 0.0;             ///< wall time of the tracing and shading
};

/// Renders `job` with `backend`; draws a progress bar on stderr if `show_progress` and the
/// render takes over a second.
RenderResult render(const RenderJob& job, const TraceBackend& backend, bool show_progress);

} // namespace kdpack::render
