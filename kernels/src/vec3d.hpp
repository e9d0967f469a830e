// A double-precision 3-vector for the geometry that is computed once and rounded to float once:
// the precomputed triangle terms, quadric roots and normals, perfect-split clipping, and the
// tests' exact references. Differences and products of float coordinates are (nearly) exact
// in double, which is the point; nothing on a trace path uses it.
#pragma once

#include "kdpack/vec.hpp"

namespace kdpack {

struct Vec3d {
    double x = 0.0, y = 0.0, z = 0.0;

    constexpr double operator[](unsigned axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
    constexpr double& operator[](unsigned axis) { return axis == 0 ? x : axis == 1 ? y : z; }
};

constexpr Vec3d widen(Point3 p) {
    return {p.x, p.y, p.z};
}
constexpr Vec3d widen(Vec3 v) {
    return {v.x, v.y, v.z};
}
constexpr Vec3d operator+(Vec3d a, Vec3d b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Vec3d operator-(Vec3d a, Vec3d b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Vec3d operator*(double s, Vec3d a) {
    return {s * a.x, s * a.y, s * a.z};
}
constexpr double dot(Vec3d a, Vec3d b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3d cross(Vec3d a, Vec3d b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

} // namespace kdpack
