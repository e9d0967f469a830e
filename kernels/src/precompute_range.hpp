// precompute_mesh in two steps, so that a parallel builder can precompute ranges of a mesh
// concurrently and join them in order: the same triangles, terms and counts as one call.
#pragma once

#include <cstddef>
#include <vector>

#include "kdpack/mesh.hpp"
#include "kdpack/triangle_accel.hpp"

namespace kdpack::detail {

/// precompute_mesh's checks: buffer lengths and index ranges. Throws kdpack::Error
/// (invalid_mesh) naming the first bad index.
void require_valid_mesh(const MeshView& mesh);

/// Appends the terms of the non-defective triangles first..last-1 of a valid mesh to `out`,
/// in order, and adds their counts to `counts` (input included).
void precompute_range(const MeshView& mesh, std::size_t first, std::size_t last,
                      std::vector<PrecomputedTriangle>& out, PrecomputeReport& counts);

} // namespace kdpack::detail
