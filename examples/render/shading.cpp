#include "shading.hpp"

#include <algorithm>
#include <cmath>

#include "kdpack_tools/random.hpp"
#include "kdpack_tools/workloads.hpp"

namespace kdpack::render {

namespace {

constexpr float kAlbedo = 0.8f;
constexpr float kAmbientWeight = 0.5f; // sky light, seen through the AO rays
constexpr float kDirectWeight = 0.5f;  // the point light

double dot_double(Vec3 a, Vec3 b) {
    return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
}

} // namespace

SurfacePoint surface_at(const tools::Mesh& mesh, const Ray& ray, const Hit& hit,
                        const Lighting& lighting) {
    const MeshView view = mesh.view();
    const Point3 a = view.corner(hit.prim, 0), b = view.corner(hit.prim, 1),
                 c = view.corner(hit.prim, 2);
    Vec3 n = tools::unit_normal(view, hit.prim); // never NaN: +y for a degenerate sliver
    SurfacePoint point;
    // The point is recomputed from the ray and the triangle's plane, in double, rather than
    // taken from the backend's t or barycentrics: two backends that find the same triangle
    // then shoot bit-identical secondary rays. Grazing rays, where the plane solve is
    // ill-conditioned, use the barycentrics instead.
    const double denom = dot_double(n, ray.direction);
    if (std::abs(denom) > 1e-3 * double(length(ray.direction))) {
        const double t = (double(n.x) * (double(a.x) - ray.origin.x) +
                          double(n.y) * (double(a.y) - ray.origin.y) +
                          double(n.z) * (double(a.z) - ray.origin.z)) /
                         denom;
        point.position = {float(ray.origin.x + t * ray.direction.x),
                          float(ray.origin.y + t * ray.direction.y),
                          float(ray.origin.z + t * ray.direction.z)};
    } else {
        point.position = affine(a, b, c, hit.u, hit.v);
    }
    if (denom > 0.0) n = -n;
    point.normal = n;
    const Vec3 to_light = lighting.light - point.position;
    const float distance = length(to_light);
    point.cos_light = distance > 0.0f ? std::max(0.0f, dot(n, to_light) / distance) : 0.0f;
    return point;
}

int secondary_rays(const SurfacePoint& point, const Lighting& lighting, std::uint64_t seed,
                   std::span<Ray> out) {
    // Offset along the normal instead of a tmin > 0: Embree asserts tnear >= 0 anyway, and
    // the offset also clears the triangle's own plane for grazing directions.
    const Point3 origin = point.position + lighting.ray_offset * point.normal;
    int count = 0;
    if (lighting.shadows && point.cos_light > 0.0f)
        out[count++] = Ray::segment(origin, lighting.light); // t in [0, 1]: stops at the light
    // A randomly shifted Fibonacci lattice ((i + a) / n, frac(b + i / phi)): far less noise
    // than independent samples for the same ray count, and still unbiased.
    tools::Rng rng(seed);
    const float shift_a = rng.uniform(), shift_b = rng.uniform();
    const float n = float(lighting.ao_samples);
    for (int i = 0; i < lighting.ao_samples; ++i) {
        const float u1 = (float(i) + shift_a) / n;
        const float u2 = std::fmod(shift_b + float(i) * 0.618033989f, 1.0f);
        const Vec3 direction = tools::cosine_direction(point.normal, u1, u2);
        out[count++] = Ray{origin, direction, 0.0f, lighting.ao_radius};
    }
    return count;
}

Rgb shade(const SurfacePoint& point, const Lighting& lighting,
          std::span<const std::uint8_t> occluded) {
    std::size_t next = 0;
    float direct = point.cos_light;
    if (lighting.shadows && point.cos_light > 0.0f && occluded[next++] != 0) direct = 0.0f;
    int open = 0;
    for (; next < occluded.size(); ++next)
        open += occluded[next] == 0 ? 1 : 0;
    const float ambient = lighting.ao_samples > 0 ? float(open) / float(lighting.ao_samples) : 1.0f;
    // White light on grey: the PNG then stores one channel (a third of the bytes).
    const float value = kAlbedo * (kAmbientWeight * ambient + kDirectWeight * direct);
    return {value, value, value};
}

Rgb background() {
    return {0.08f, 0.08f, 0.08f}; // dark, so that lit silhouettes stand out
}

std::uint64_t AoShader::trace(std::span<const PrimaryHit> hits, int sample, std::span<Rgb> sums) {
    points_.clear();
    first_ray_.clear();
    rays_.resize(hits.size() * std::size_t(max_secondary_rays(lighting_)));
    int count = 0;
    for (const PrimaryHit& h : hits) {
        points_.push_back(surface_at(meshes_[h.hit.geom], h.ray, h.hit, lighting_));
        first_ray_.push_back(count);
        count += secondary_rays(points_.back(), lighting_, pixel_seed(h.pixel, sample, 1),
                                std::span(rays_).subspan(std::size_t(count)));
    }
    first_ray_.push_back(count);
    if (count == 0) return 0;
    occluded_.resize(std::size_t(count));
    backend_.occluded(std::span(rays_).first(std::size_t(count)), occluded_);
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const int first = first_ray_[i];
        const Rgb c = shade(points_[i], lighting_,
                            std::span<const std::uint8_t>(occluded_).subspan(
                                std::size_t(first), std::size_t(first_ray_[i + 1] - first)));
        Rgb& sum = sums[hits[i].local];
        sum = {sum.r + c.r, sum.g + c.g, sum.b + c.b};
    }
    return std::uint64_t(count);
}

} // namespace kdpack::render
