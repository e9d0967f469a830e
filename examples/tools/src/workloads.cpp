#include "kdpack_tools/workloads.hpp"

#include <cmath>
#include <numbers>

#include "kdpack/error.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::tools {

namespace {

/// The mesh of each hit's triangle: one mesh for every hit, or the geometry hit.geom names.
class HitMeshes {
  public:
    explicit HitMeshes(const MeshView& mesh) : one_(&mesh) {}
    explicit HitMeshes(std::span<const SceneGeometry> geometries) : geometries_(geometries) {}

    /// The mesh of `hit`'s triangle, or nullptr when no geometry or triangle has its ids.
    const MeshView* of(const Hit& hit) const {
        const MeshView* mesh = one_;
        if (mesh == nullptr && hit.geom < geometries_.size()) mesh = &geometries_[hit.geom].mesh;
        return mesh != nullptr && hit.prim < mesh->triangle_count() ? mesh : nullptr;
    }

  private:
    const MeshView* one_ = nullptr;
    std::span<const SceneGeometry> geometries_;
};

/// The hit point from the barycentrics (the same for every engine that reports the same hit)
/// and the normal turned towards the side the ray came from.
struct Surface {
    Point3 point;
    Vec3 normal;
};

Surface surface_at(const MeshView& mesh, const Ray& ray, const Hit& hit) {
    const Point3 p = affine(mesh.corner(hit.prim, 0), mesh.corner(hit.prim, 1),
                            mesh.corner(hit.prim, 2), hit.u, hit.v);
    Vec3 n = unit_normal(mesh, hit.prim);
    if (dot(n, ray.direction) > 0.0f) n = -n;
    return {p, n};
}

void check_sizes(std::span<const Ray> primary, std::span<const Hit> hits, const HitMeshes& meshes) {
    if (primary.size() != hits.size())
        throw Error(ErrorCode::invalid_argument, "workloads: primary rays and hits differ in size");
    for (const Hit& h : hits)
        if (h.valid() && meshes.of(h) == nullptr)
            throw Error(ErrorCode::invalid_argument, "workloads: hit names a missing triangle");
}

/// Independent random stream per primary ray: the seed mixed with the ray's index.
Rng rng_for(std::uint64_t seed, std::size_t index) {
    Rng mix(seed ^ (0x9e3779b97f4a7c15ull * (index + 1)));
    return Rng(mix.next_u64());
}

} // namespace

float offset_epsilon(const Box3& b) {
    return b.empty() ? 0.0f : 1e-4f * length(b.diagonal());
}

float ao_distance(const Box3& b) {
    return b.empty() ? 0.0f : 0.05f * length(b.diagonal());
}

Point3 default_light(const Box3& b) {
    const Point3 c = b.center();
    return {c.x, b.lo.y + 0.95f * (b.hi.y - b.lo.y), c.z};
}

Vec3 unit_normal(const MeshView& mesh, std::uint32_t prim) {
    const Vec3 n = cross(mesh.corner(prim, 1) - mesh.corner(prim, 0),
                         mesh.corner(prim, 2) - mesh.corner(prim, 0));
    const float len = length(n);
    return len > 0.0f && std::isfinite(len) ? n / len : Vec3{0.0f, 1.0f, 0.0f};
}

Vec3 cosine_direction(Vec3 n, float u1, float u2) {
    // An orthonormal basis around n (Duff et al. 2017, "Building an orthonormal basis,
    // revisited"): branch-free apart from the sign, no normalisation needed.
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    const Vec3 t{1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    const Vec3 s{b, sign + n.y * n.y * a, -n.y};
    const float r = std::sqrt(u1);
    const float phi = 2.0f * std::numbers::pi_v<float> * u2;
    const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
    return r * std::cos(phi) * t + r * std::sin(phi) * s + z * n;
}

namespace {

SecondaryRays shadow_rays(const HitMeshes& meshes, std::span<const Ray> primary,
                          std::span<const Hit> hits, Point3 light, float epsilon) {
    check_sizes(primary, hits, meshes);
    SecondaryRays out;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].valid()) continue;
        const Surface s = surface_at(*meshes.of(hits[i]), primary[i], hits[i]);
        out.rays.push_back(Ray::segment(s.point + epsilon * s.normal, light));
        out.primary.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
}

SecondaryRays ao_rays(const HitMeshes& meshes, std::span<const Ray> primary,
                      std::span<const Hit> hits, float epsilon, float tmax, std::uint64_t seed,
                      int per_hit) {
    check_sizes(primary, hits, meshes);
    SecondaryRays out;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].valid()) continue;
        const Surface s = surface_at(*meshes.of(hits[i]), primary[i], hits[i]);
        Rng rng = rng_for(seed, i);
        for (int k = 0; k < per_hit; ++k) {
            const float u1 = rng.uniform(), u2 = rng.uniform();
            out.rays.push_back(
                {s.point + epsilon * s.normal, cosine_direction(s.normal, u1, u2), 0.0f, tmax});
            out.primary.push_back(static_cast<std::uint32_t>(i));
        }
    }
    return out;
}

} // namespace

SecondaryRays shadow_rays(const MeshView& mesh, std::span<const Ray> primary,
                          std::span<const Hit> hits, Point3 light, float epsilon) {
    return shadow_rays(HitMeshes(mesh), primary, hits, light, epsilon);
}

SecondaryRays shadow_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                          std::span<const Hit> hits, Point3 light, float epsilon) {
    return shadow_rays(HitMeshes(geometries), primary, hits, light, epsilon);
}

SecondaryRays ao_rays(const MeshView& mesh, std::span<const Ray> primary, std::span<const Hit> hits,
                      float epsilon, float tmax, std::uint64_t seed, int per_hit) {
    return ao_rays(HitMeshes(mesh), primary, hits, epsilon, tmax, seed, per_hit);
}

SecondaryRays ao_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                      std::span<const Hit> hits, float epsilon, float tmax, std::uint64_t seed,
                      int per_hit) {
    return ao_rays(HitMeshes(geometries), primary, hits, epsilon, tmax, seed, per_hit);
}

// One unbounded cosine ray per hit: the AO generator's first ray, without its length.
SecondaryRays diffuse_rays(const MeshView& mesh, std::span<const Ray> primary,
                           std::span<const Hit> hits, float epsilon, std::uint64_t seed) {
    return ao_rays(mesh, primary, hits, epsilon, kInfinity, seed, 1);
}

SecondaryRays diffuse_rays(std::span<const SceneGeometry> geometries, std::span<const Ray> primary,
                           std::span<const Hit> hits, float epsilon, std::uint64_t seed) {
    return ao_rays(geometries, primary, hits, epsilon, kInfinity, seed, 1);
}

} // namespace kdpack::tools
