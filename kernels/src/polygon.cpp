#include "kdpack/polygon.hpp"

#include <cmath>
#include <cstddef>

namespace kdpack {

namespace {

/// The 2-D coordinates (u, v) that remain after dropping `axis`, in cyclic order so that the
/// 2-D cross product of two projected vectors is their 3-D cross product's `axis` component.
struct Projection {
    int u, v;
    explicit Projection(int axis) : u((axis + 1) % 3), v((axis + 2) % 3) {}
};

bool all_finite(std::span<const Point3> vertices) {
    for (const Point3& p : vertices)
        if (!is_finite(p)) return false;
    return true;
}

/// Even-odd crossing test of the point q (relative to vertices[0], already projected) against
/// the loop. A horizontal ray from q towards +u crosses an edge a -> b when the edge
/// straddles q's v (a vertex exactly at q.v counts as below q: the +dv of the boundary rule) and
/// q lies strictly left of the upward-directed edge (the +du: a point exactly on the edge's
/// line does not count). The orientation o = (b - a) x (q - a) decides without division.
bool crosses_odd(std::span<const Point3> vertices, Projection p, float qu, float qv) {
    const Point3 origin = vertices[0];
    bool inside = false;
    const std::size_t n = vertices.size();
    for (std::size_t e = 0; e < n; ++e) {
        const Vec3 a = vertices[e] - origin, b = vertices[e + 1 == n ? 0 : e + 1] - origin;
        const bool a_above = a[p.v] > qv, b_above = b[p.v] > qv;
        if (a_above == b_above) continue;
        const float o = (b[p.u] - a[p.u]) * (qv - a[p.v]) - (b[p.v] - a[p.v]) * (qu - a[p.u]);
        if (b_above ? o > 0.0f : o < 0.0f) inside = !inside; // b above: the edge goes up
    }
    return inside;
}

} // namespace

Vec3 newell_normal(std::span<const Point3> vertices) {
    if (vertices.size() < 3) return {};
    const Point3 origin = vertices[0];
    Vec3 n{};
    const std::size_t count = vertices.size();
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 a = vertices[i] - origin, b = vertices[i + 1 == count ? 0 : i + 1] - origin;
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

float projected_signed_area(std::span<const Point3> vertices, int axis) {
    if (vertices.size() < 3) return 0.0f;
    const Projection p(axis);
    const Point3 origin = vertices[0];
    // Fan from vertex 0: the first and last edges touch the origin and contribute zero.
    float twice = 0.0f;
    for (std::size_t i = 1; i + 1 < vertices.size(); ++i) {
        const Vec3 a = vertices[i] - origin, b = vertices[i + 1] - origin;
        twice += a[p.u] * b[p.v] - b[p.u] * a[p.v];
    }
    return 0.5f * twice;
}

float area(std::span<const Point3> vertices) {
    if (vertices.size() < 3 || !all_finite(vertices)) return 0.0f;
    const Vec3 n = newell_normal(vertices);
    const int k = dominant_axis(n);
    if (!(n[k] != 0.0f) || !is_finite(n)) return 0.0f;
    // |N_k| / |N| is the cosine between the polygon's plane and the projection plane.
    return std::fabs(projected_signed_area(vertices, k)) * (length(n) / std::fabs(n[k]));
}

bool contains_projected(std::span<const Point3> vertices, int axis, Point3 p) {
    if (vertices.size() < 3 || !all_finite(vertices) || !is_finite(p)) return false;
    const Projection proj(axis);
    const Vec3 q = p - vertices[0];
    return crosses_odd(vertices, proj, q[proj.u], q[proj.v]);
}

std::optional<PolygonHit> intersect(std::span<const Point3> vertices, const Ray& ray) {
    if (vertices.size() < 3 || !all_finite(vertices)) return std::nullopt;
    if (!is_finite(ray.origin) || !is_finite(ray.direction)) return std::nullopt;
    const Vec3 n = newell_normal(vertices);
    const int k = dominant_axis(n);
    if (!(n[k] != 0.0f) || !is_finite(n)) return std::nullopt; // zero area or overflow

    const float denominator = dot(ray.direction, n);
    if (denominator == 0.0f) return std::nullopt; // parallel: reported, never divided
    const Vec3 to_first = vertices[0] - ray.origin;
    const float t = dot(to_first, n) / denominator;
    if (!is_finite(t) || !ray.contains(t)) return std::nullopt;

    // H - V0 formed as t D - (V0 - O), as in the triangle kernel (rounding relative to the ray
    // origin, not at the scale of |H|).
    const Vec3 h = t * ray.direction - to_first;
    const Projection proj(k);
    if (!crosses_odd(vertices, proj, h[proj.u], h[proj.v])) return std::nullopt;
    const Point3 point = ray.at(t);
    if (!is_finite(point)) return std::nullopt;
    return PolygonHit{t, point};
}

} // namespace kdpack
