// Points and vectors in 3-D, single precision.
//
// Points and vectors are distinct types, as in affine geometry: point - point is a vector,
// point + vector is a point, and there is no point + point. An affine combination of points
// (weights summing to one) is spelled out explicitly with `affine()` or `lerp()`, so the
// type system catches the classic "added two positions" bug.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace kdpack {

/// A displacement in 3-D space.
struct Vec3 {
    float x = 0.0f, y = 0.0f, z = 0.0f;

    constexpr float operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
    constexpr float& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
    friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

/// A position in 3-D space.
struct Point3 {
    float x = 0.0f, y = 0.0f, z = 0.0f;

    constexpr float operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
    constexpr float& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
    friend constexpr bool operator==(const Point3&, const Point3&) = default;
};

// --- vector space ----------------------------------------------------------------------------
constexpr Vec3 operator+(Vec3 a, Vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Vec3 operator-(Vec3 a, Vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Vec3 operator-(Vec3 a) {
    return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(Vec3 a, float s) {
    return {a.x * s, a.y * s, a.z * s};
}
constexpr Vec3 operator*(float s, Vec3 a) {
    return a * s;
}
constexpr Vec3 operator/(Vec3 a, float s) {
    return {a.x / s, a.y / s, a.z / s};
}
constexpr Vec3& operator+=(Vec3& a, Vec3 b) {
    return a = a + b;
}
constexpr Vec3& operator-=(Vec3& a, Vec3 b) {
    return a = a - b;
}
constexpr Vec3& operator*=(Vec3& a, float s) {
    return a = a * s;
}

constexpr float dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr float length_squared(Vec3 a) {
    return dot(a, a);
}
inline float length(Vec3 a) {
    return std::sqrt(length_squared(a));
}
/// Unit vector along `a`; a zero vector stays zero-length and yields NaN components, so callers
/// that may see zero vectors must check `length_squared` first.
inline Vec3 normalize(Vec3 a) {
    return a / length(a);
}
/// Component-wise product (scaling by per-axis factors).
constexpr Vec3 hadamard(Vec3 a, Vec3 b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}
inline Vec3 abs(Vec3 a) {
    return {std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)};
}

/// Index (0, 1, 2 for x, y, z) of the component with the largest magnitude; ties go to the
/// lower axis so the choice is deterministic.
inline int dominant_axis(Vec3 a) {
    const Vec3 m = abs(a);
    if (m.x >= m.y && m.x >= m.z) return 0;
    return m.y >= m.z ? 1 : 2;
}

// --- affine space ----------------------------------------------------------------------------
constexpr Vec3 operator-(Point3 a, Point3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Point3 operator+(Point3 p, Vec3 v) {
    return {p.x + v.x, p.y + v.y, p.z + v.z};
}
constexpr Point3 operator-(Point3 p, Vec3 v) {
    return {p.x - v.x, p.y - v.y, p.z - v.z};
}
constexpr Point3& operator+=(Point3& p, Vec3 v) {
    return p = p + v;
}

/// The vector from the origin to `p` (its coordinates as a displacement).
constexpr Vec3 to_vec(Point3 p) {
    return {p.x, p.y, p.z};
}
/// The point reached from the origin by `v`.
constexpr Point3 to_point(Vec3 v) {
    return {v.x, v.y, v.z};
}

/// (1 - t) a + t b, written as a + t (b - a) so that it is exact at t = 0.
constexpr Point3 lerp(Point3 a, Point3 b, float t) {
    return a + t * (b - a);
}
/// Affine combination w0 a + w1 b + w2 c with w0 = 1 - w1 - w2 (barycentric coordinates).
constexpr Point3 affine(Point3 a, Point3 b, Point3 c, float w1, float w2) {
    return a + w1 * (b - a) + w2 * (c - a);
}

constexpr Point3 min(Point3 a, Point3 b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
constexpr Point3 max(Point3 a, Point3 b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

inline bool is_finite(float v) {
    return std::isfinite(v);
}
inline bool is_finite(Vec3 a) {
    return is_finite(a.x) && is_finite(a.y) && is_finite(a.z);
}
inline bool is_finite(Point3 a) {
    return is_finite(a.x) && is_finite(a.y) && is_finite(a.z);
}

} // namespace kdpack
