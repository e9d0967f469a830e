// Secondary ray workloads generated from primary hits: shadow rays to a point light, ambient
// occlusion rays and diffuse bounce rays (docs/scenes.md, "Workloads: workloads.hpp"). Every
// generator is deterministic (ray i's random numbers depend only on the seed and the index of its
// primary ray, so the result does not depend on thread count or order) and writes plain
// std::vector<kdpack::Ray> buffers that any engine can trace.
//
// Self-intersection: a secondary ray starts at the hit point moved along the geometric normal,
// to the side the primary ray came from, by `epsilon`. offset_epsilon() gives
// 1e-4 x the scene diagonal: far above float rounding at the hit (about 1e-7 relative to the
// coordinates, which are at most the diagonal away from the origin in the shared scenes) and
// far below any feature size that matters for the workload (the AO radius is 500 times larger).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::tools {

/// Secondary rays and, for each, the index of the primary ray whose hit spawned it.
struct SecondaryRays {
    std::vector<Ray> rays;
    std::vector<std::uint32_t> primary;
};

/// 1e-4 x the length of the diagonal of `scene_bounds` (see the header comment).
float offset_epsilon(const Box3& scene_bounds);
/// The AO ray length: 5 % of the length of the scene diagonal.
float ao_distance(const Box3& scene_bounds);
/// A point light inside the scene: above the centre at 95 % of the way to the top of the
/// bounds (under the ceiling of the room scenes, over the heads of the objects).
Point3 default_light(const Box3& scene_bounds);

/// Unit geometric normal of triangle `prim` (cross(B - A, C - A), the winding's side); +y for
/// a zero-area triangle.
Vec3 unit_normal(const MeshView& mesh, std::uint32_t prim);

/// A cosine-distributed unit direction about unit `n` from two uniforms in [0, 1)
/// (Malley's method: uniform on the disk, projected up).
Vec3 cosine_direction(Vec3 n, float u1, float u2);

// Each generator reads the hit triangles from one mesh (every hit is on `mesh`, hit.geom is not
// read) or from the geometries of a scene (hits[i].prim is a triangle of
// geometries[hits[i].geom].mesh, kdpack::Scene's and EmbreeScene's numbering). A valid hit that
// names a missing geometry or triangle is an Error (invalid_argument).

/// One segment per primary hit from the offset hit point to `light` (window [0, 1]), for
/// any-hit queries. Primary rays with !hits[i].valid() spawn nothing.
SecondaryRays shadow_rays(const MeshView& mesh, std::span<const Ray> primary,
                          std::span<const Hit> hits, Point3 light, float epsilon);
SecondaryRays shadow_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                          std::span<const Hit> hits, Point3 light, float epsilon);

/// `per_hit` cosine-distributed rays per primary hit about the normal facing the primary ray,
/// window [0, tmax], for any-hit queries.
SecondaryRays ao_rays(const MeshView& mesh, std::span<const Ray> primary, std::span<const Hit> hits,
                      float epsilon, float tmax, std::uint64_t seed, int per_hit = 8);
SecondaryRays ao_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                      std::span<const Hit> hits, float epsilon, float tmax, std::uint64_t seed,
                      int per_hit = 8);

/// One cosine-distributed ray per primary hit, window [0, inf), for closest-hit queries.
SecondaryRays diffuse_rays(const MeshView& mesh, std::span<const Ray> primary,
                           std::span<const Hit> hits, float epsilon, std::uint64_t seed);
SecondaryRays diffuse_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                           std::span<const Hit> hits, float epsilon, std::uint64_t seed);

} // namespace kdpack::tools
