// Ray-triangle intersection by plane hit and dominant-axis projection: the scalar reference
// that every SIMD triangle kernel is tested against.
//
// The algorithm of the design notes (projection method, as in Badouel, "An efficient
// ray-polygon intersection", Graphics Gems 1990, and Wald's thesis 2004): intersect the
// triangle's plane, then solve for barycentric coordinates in 2-D after dropping the axis k
// of the normal's largest component (k = x -> YZ, y -> ZX, z -> XY: cyclic, so the 2-D cross
// product of the edges is exactly the normal's k component, with its sign). With b = B - A,
// c = C - A, h = H - A projected to 2-D, h = u b + v c is solved by Cramer's rule:
//   u = (hx cy - hy cx) / (bx cy - by cx)   weight of B  (beta)
//   v = (bx hy - by hx) / (bx cy - by cx)   weight of C  (gamma)
// so H = affine(A, B, C, u, v). Edges are inclusive: u >= 0, v >= 0, u + v <= 1.
// Tolerances and the order of operations: docs/numerics.md, section "Triangle".
#pragma once

#include <optional>

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// A triangle by its three vertices; the geometric normal is cross(b - a, c - a).
struct Triangle {
    Point3 a, b, c;
};

/// A ray-triangle hit: parameter t and barycentric coordinates, hit point =
/// affine(a, b, c, u, v), i.e. u = beta is the weight of b and v = gamma the weight of c.
struct TriangleHit {
    float t, u, v;
};

/// Ray-triangle intersection within [ray.tmin, ray.tmax], both sides of the triangle (no
/// culling). Returns no hit for rays parallel to the plane (D.N == 0, including rays lying
/// in it), for degenerate triangles (zero area, non-finite vertices, or a normal that
/// overflows float) and for non-finite rays; a returned t, u, v is always finite with u, v, u + v
/// in [0, 1].
inline std::optional<TriangleHit> intersect(const Triangle& tri, const Ray& ray) {
    const Vec3 b = tri.b - tri.a, c = tri.c - tri.a;
    const Vec3 n = cross(b, c);
    const int k = dominant_axis(n);
    // A zero-area triangle has n == 0 and so n[k] == 0; NaN vertices make n[k] NaN.
    if (!(n[k] != 0.0f) || !is_finite(n)) return std::nullopt;

    // An infinite direction could give t = x / inf = 0 with finite projected coordinates:
    // reject non-finite rays explicitly rather than rely on NaN propagation.
    if (!is_finite(ray.origin) || !is_finite(ray.direction)) return std::nullopt;
    const float denominator = dot(ray.direction, n);
    if (denominator == 0.0f) return std::nullopt; // parallel: reported, never divided
    const Vec3 to_a = tri.a - ray.origin;
    const float t = dot(to_a, n) / denominator; // t = (A - O).N / (D.N)
    if (!is_finite(t) || !ray.contains(t)) return std::nullopt;

    // h = H - A formed as t D - (A - O): its rounding scales with the distances |A - O| and
    // |t D| from the ray origin, not with |H| as rounding H = O + t D first would (matters
    // for a triangle and ray both far from the coordinate origin).
    const Vec3 h = t * ray.direction - to_a;
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    // n[k] == b[i] c[j] - b[j] c[i], the 2-D determinant, computed once above.
    const float inv_det = 1.0f / n[k];
    const float u = (h[i] * c[j] - h[j] * c[i]) * inv_det;
    const float v = (b[i] * h[j] - b[j] * h[i]) * inv_det;
    // Also rejects NaN, and bounds u and v to [0, 1].
    if (!(u >= 0.0f && v >= 0.0f && u + v <= 1.0f)) return std::nullopt;
    return TriangleHit{t, u, v};
}

} // namespace kdpack
