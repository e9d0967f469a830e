// TEMPORARY: see interim_support.hpp.
#include "interim_support.hpp"

#include <cmath>
#include <pmmintrin.h>
#include <xmmintrin.h>

namespace kdpack::bench::interim {

Camera Camera::look_at(Point3 eye, Point3 target, float vfov_deg) {
    Camera c;
    c.eye = eye;
    c.forward = normalize(target - eye);
    const Vec3 world_up = std::fabs(c.forward.y) > 0.99f ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
    c.right = normalize(cross(c.forward, world_up));
    c.up = cross(c.right, c.forward);
    c.tan_half_fov = std::tan(vfov_deg * 3.14159265f / 360.0f);
    return c;
}

Ray Camera::ray(float px, float py, int width, int height) const {
    const float aspect = float(width) / float(height);
    const float sx = (2.0f * px / float(width) - 1.0f) * tan_half_fov * aspect;
    const float sy = (1.0f - 2.0f * py / float(height)) * tan_half_fov;
    return Ray::half_line(eye, normalize(forward + sx * right + sy * up));
}

View view_for(const std::string& stem, const Box3& b) {
    const Vec3 d = b.hi - b.lo;
    const Point3 c = lerp(b.lo, b.hi, 0.5f);
    // The support library's view table (benchmarks/support camera table, being committed).
    if (stem == "bunny") return {{-0.02f, 0.13f, 0.24f}, {-0.017f, 0.105f, 0.0f}, 45.0f};
    if (stem == "sponza-dabrovic") return {{-13.5f, 2.2f, 0.0f}, {10.0f, 5.5f, 0.0f}, 65.0f};
    if (stem == "sibenik") return {{-16.0f, -11.0f, 0.0f}, {10.0f, -8.0f, 0.0f}, 65.0f};
    if (stem == "conference") return {{1550.0f, 420.0f, 550.0f}, {300.0f, 120.0f, -300.0f}, 65.0f};
    if (stem.rfind("dragon", 0) == 0) return {{0.05f, 0.16f, 0.27f}, {-0.006f, 0.12f, 0.0f}, 45.0f};
    if (stem == "teapot") return {{1.7f, 3.4f, 6.0f}, {0.2f, 1.4f, 0.0f}, 45.0f};
    if (stem == "cornell_box") return {{278.0f, 273.0f, -800.0f}, {278.0f, 273.0f, 0.0f}, 39.3f};
    if (stem == "default") return {{-9.0f, 5.5f, 9.0f}, {1.0f, 0.8f, -1.0f}, 60.0f};
    return {c + Vec3{0.1f * d.x, 0.4f * d.y, 1.6f * std::max({d.x, d.y, d.z})}, c, 45.0f};
}

Vec3 unit_normal(const tools::Mesh& mesh, std::uint32_t prim) {
    const MeshView v = mesh.view();
    const Point3 a = v.corner(prim, 0);
    const Vec3 n = cross(v.corner(prim, 1) - a, v.corner(prim, 2) - a);
    const float len = length(n);
    return len > 0.0f ? n / len : Vec3{0, 0, 1};
}

Vec3 cosine_direction(Vec3 n, tools::Rng& rng) {
    const float u1 = rng.uniform(), u2 = rng.uniform();
    const float r = std::sqrt(u1), phi = 2.0f * 3.14159265f * u2;
    const Vec3 t = std::fabs(n.x) > 0.5f ? normalize(cross(n, Vec3{0, 1, 0}))
                                         : normalize(cross(n, Vec3{1, 0, 0}));
    const Vec3 s = cross(n, t);
    return normalize(r * std::cos(phi) * t + r * std::sin(phi) * s +
                     std::sqrt(std::max(0.0f, 1.0f - u1)) * n);
}

} // namespace kdpack::bench::interim
