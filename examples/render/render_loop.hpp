// The render loop: the image is cut into 16 x 16 pixel tiles spread over the threads
// (tools::parallel_for_tiles). Per tile and per sample: 16 primary packets of 4 x 4 pixels
// through TraceBackend::intersect, then every shadow and AO ray of the tile as one stream
// through TraceBackend::occluded, then shading.
#pragma once

#include <cstdint>
#include <vector>

#include "backend.hpp"
#include "image.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "options.hpp"
#include "shading.hpp"

namespace kdpack::render {

/// Everything a render needs besides the backend.
struct RenderJob {
    const tools::Mesh* mesh = nullptr; ///< the triangles the backend traces (for normals)
    tools::View view;                  ///< camera (kdpack_tools/camera.hpp)
    Lighting lighting;
    int width = 512;
    int height = 512;
    int spp = 1;
    int threads = 2;
    ImageKind kind = ImageKind::shaded; ///< shaded, normals or depth (steps: debug_views.hpp)
};

/// What a render made, and what it cost.
struct RenderResult {
    Image image;
    /// Primary hit prim of every pixel's first sample (kInvalidPrim: background), to tell
    /// why two backends' images differ.
    std::vector<std::uint32_t> primary_prims;
    std::uint64_t primary_rays = 0;
    std::uint64_t secondary_rays = 0; ///< shadow + AO rays
    double seconds = 0.0;             ///< wall time of the tracing and shading
};

/// Renders `job` with `backend`; draws a progress bar on stderr if `show_progress` and the
/// render takes over a second.
RenderResult render(const RenderJob& job, const TraceBackend& backend, bool show_progress);

} // namespace kdpack::render
