#include "shading.hpp"

#include <algorithm>
#include <cmath>

#include "kdpack_tools/random.hpp"

namespace kdpack::render {

namespace {

constexpr float kAlbedo = 0.8f;
constexpr float kAmbientWeight = 0.5f; // sky light, seen through the AO rays
constexpr float kDirectWeight = 0.5f;  // the point light

Point3 vertex(const tools::Mesh& mesh, std::uint32_t index) {
    const float* p = &mesh.positions[3 * std::size_t(index)];
    return {p[0], p[1], p[2]};
}

// TEMPORARY until the support library's AO ray generator lands: a cosine-distributed
// direction around unit `n` (Malley's method in the branchless orthonormal basis of Duff et
// al., "Building an Orthonormal Basis, Revisited", JCGT 2017).
Vec3 cosine_hemisphere(Vec3 n, float u1, float u2) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    const Vec3 t1{1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    const Vec3 t2{b, sign + n.y * n.y * a, -n.y};
    const float r = std::sqrt(u1), phi = 6.28318531f * u2;
    return r * std::cos(phi) * t1 + r * std::sin(phi) * t2 + std::sqrt(1.0f - u1) * n;
}

double dot_double(Vec3 a, Vec3 b) {
    return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
}

} // namespace

SurfacePoint surface_at(const tools::Mesh& mesh, const Ray& ray, const Hit& hit,
                        const Lighting& lighting) {
    const std::uint32_t* tri = &mesh.indices[3 * std::size_t(hit.prim)];
    const Point3 a = vertex(mesh, tri[0]), b = vertex(mesh, tri[1]), c = vertex(mesh, tri[2]);
    Vec3 n = normalize(cross(b - a, c - a));
    // A sliver whose cross product underflows still gets hit; face the eye rather than
    // hand NaN rays to the backends (Embree asserts on them).
    if (!is_finite(n)) n = -normalize(ray.direction);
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
        const Vec3 direction = cosine_hemisphere(point.normal, u1, u2);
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

} // namespace kdpack::render
