// TEMPORARY: the pieces the support library (benchmarks/support: camera and view table,
// workload generators) is about to provide. Deleted as soon as those land.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "kdpack/box.hpp"
#include "kdpack/ray.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::bench::interim {

struct Camera {
    Point3 eye;
    Vec3 forward, right, up;
    float tan_half_fov = 0.5f;
    static Camera look_at(Point3 eye, Point3 target, float vfov_deg);
    /// The ray through image position (px, py) of a width x height image (y down).
    Ray ray(float px, float py, int width, int height) const;
};

struct View {
    Point3 eye, target;
    float vfov_deg = 60.0f;
};
/// The view of a shared scene by file stem, or one framing `bounds` for anything else.
View view_for(const std::string& stem, const Box3& bounds);

/// Unit geometric normal of triangle `prim` (z for a degenerate one).
Vec3 unit_normal(const tools::Mesh& mesh, std::uint32_t prim);
/// Cosine-distributed direction about unit `n`.
Vec3 cosine_direction(Vec3 n, tools::Rng& rng);

} // namespace kdpack::bench::interim
