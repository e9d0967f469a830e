// Quadric constructors, the stable root solve and the clipped shapes (see quadric.hpp).
#include "kdpack/quadric.hpp"

#include <cmath>
#include <string>

#include "kdpack/error.hpp"
#include "vec3d.hpp"

namespace kdpack {
namespace {

double evaluate(const Quadric& q, Vec3d p) {
    return p.x * (double(q.xx) * p.x + double(q.xy) * p.y + double(q.xz) * p.z + q.x) +
           p.y * (double(q.yy) * p.y + double(q.yz) * p.z + q.y) +
           p.z * (double(q.zz) * p.z + q.z) + q.k;
}
Vec3d gradient_at(const Quadric& q, Vec3d p) {
    return {2.0 * q.xx * p.x + double(q.xy) * p.y + double(q.xz) * p.z + q.x,
            2.0 * q.yy * p.y + double(q.xy) * p.x + double(q.yz) * p.z + q.y,
            2.0 * q.zz * p.z + double(q.xz) * p.x + double(q.yz) * p.y + q.z};
}
// The homogeneous quadratic part of f at a direction: the t^2 coefficient on a ray.
double quadratic_part(const Quadric& q, Vec3d d) {
    return d.x * (double(q.xx) * d.x + double(q.xy) * d.y + double(q.xz) * d.z) +
           d.y * (double(q.yy) * d.y + double(q.yz) * d.z) + double(q.zz) * d.z * d.z;
}
// Unit vector along g, or zero when g is zero or not finite (a singular point of the surface).
Vec3 unit_or_zero(Vec3d g) {
    const double len = std::sqrt(dot(g, g));
    if (!(len > 0.0) || !std::isfinite(len)) return {0, 0, 0};
    return {float(g.x / len), float(g.y / len), float(g.z / len)};
}

bool coefficients_finite(const Quadric& q) {
    for (float c : {q.xx, q.yy, q.zz, q.xy, q.xz, q.yz, q.x, q.y, q.z, q.k})
        if (!std::isfinite(c)) return false;
    return true;
}
bool valid_input(const Quadric& q, const Ray& ray) {
    return coefficients_finite(q) && is_finite(ray.origin) && is_finite(ray.direction) &&
           ray.tmin <= ray.tmax; // also false for NaN bounds
}

float require_positive(float value, const char* what) {
    if (!(value > 0.0f) || !std::isfinite(value))
        throw Error(ErrorCode::invalid_argument, std::string(what) +
                                                     " must be positive and finite, got " +
                                                     std::to_string(value));
    return value;
}
// 1 / a^2 for a semi-axis a, rounded once.
float inverse_square(float axis, const char* what) {
    const double a = require_positive(axis, what);
    return float(1.0 / (a * a));
}

} // namespace

Quadric Quadric::sphere(Point3 center, float radius) {
    require_positive(radius, "Quadric::sphere radius");
    if (!is_finite(center)) throw Error(ErrorCode::invalid_argument, "Quadric::sphere centre");
    const Vec3d c = widen(center);
    Quadric q;
    q.xx = q.yy = q.zz = 1.0f;
    q.x = -2.0f * center.x; // exact: scaling by 2
    q.y = -2.0f * center.y;
    q.z = -2.0f * center.z;
    q.k = float(dot(c, c) - double(radius) * radius);
    return q;
}

Quadric Quadric::ellipsoid(Vec3 semi_axes) {
    Quadric q;
    q.xx = inverse_square(semi_axes.x, "Quadric::ellipsoid semi-axis a");
    q.yy = inverse_square(semi_axes.y, "Quadric::ellipsoid semi-axis b");
    q.zz = inverse_square(semi_axes.z, "Quadric::ellipsoid semi-axis c");
    q.k = -1.0f;
    return q;
}

Quadric Quadric::cylinder(float radius) {
    require_positive(radius, "Quadric::cylinder radius");
    Quadric q;
    q.xx = q.yy = 1.0f;
    q.k = float(-double(radius) * radius);
    return q;
}

Quadric Quadric::cone(float slope) {
    require_positive(slope, "Quadric::cone slope");
    Quadric q;
    q.xx = q.yy = 1.0f;
    q.zz = float(-double(slope) * slope);
    return q;
}

Quadric Quadric::elliptic_paraboloid(float a, float b) {
    Quadric q;
    q.xx = inverse_square(a, "Quadric::elliptic_paraboloid a");
    q.yy = inverse_square(b, "Quadric::elliptic_paraboloid b");
    q.z = -1.0f;
    return q;
}

Quadric Quadric::hyperboloid_one_sheet(Vec3 semi_axes) {
    Quadric q;
    q.xx = inverse_square(semi_axes.x, "Quadric::hyperboloid_one_sheet a");
    q.yy = inverse_square(semi_axes.y, "Quadric::hyperboloid_one_sheet b");
    q.zz = -inverse_square(semi_axes.z, "Quadric::hyperboloid_one_sheet c");
    q.k = -1.0f;
    return q;
}

Quadric Quadric::hyperboloid_two_sheets(Vec3 semi_axes) {
    Quadric q = hyperboloid_one_sheet(semi_axes);
    q.k = 1.0f;
    return q;
}

Quadric Quadric::tapered_cylinder(float s) {
    if (!(s >= 0.0f) || !std::isfinite(s))
        throw Error(ErrorCode::invalid_argument,
                    "Quadric::tapered_cylinder needs a finite s >= 0, got " + std::to_string(s));
    // x^2 + y^2 - (1 + m z)^2 with m = s - 1, expanded: -m^2 z^2 - 2 m z - 1.
    const double m = double(s) - 1.0;
    Quadric q;
    q.xx = q.yy = 1.0f;
    q.zz = float(-m * m);
    q.z = float(-2.0 * m);
    q.k = -1.0f;
    return q;
}

double Quadric::value(Point3 p) const {
    return evaluate(*this, widen(p));
}

Vec3 Quadric::gradient(Point3 p) const {
    const Vec3d g = gradient_at(*this, widen(p));
    return {float(g.x), float(g.y), float(g.z)};
}

Vec3 quadric_normal(const Quadric& q, Point3 p) {
    return unit_or_zero(gradient_at(q, widen(p)));
}

QuadricRoots intersect(const Quadric& q, const Ray& ray) {
    QuadricRoots out;
    if (!valid_input(q, ray)) return out;
    const Vec3d o = widen(ray.origin), d = widen(ray.direction);
    // f(O + tD) = a t^2 + 2 half_b t + c.
    const double a = quadratic_part(q, d);
    const double half_b = dot(gradient_at(q, o), d) * 0.5;
    const double c = evaluate(q, o);

    // Every real root, ascending, and whether t -> -inf is inside; crossings alternate.
    double roots[2];
    int n = 0;
    bool inside = false;
    if (a == 0.0) {
        if (half_b == 0.0) {
            inside = c < 0.0; // f is constant along the ray
        } else {
            roots[n++] = -c / (2.0 * half_b);
            inside = half_b > 0.0; // f -> -inf as t -> -inf
        }
    } else {
        inside = a < 0.0;
        // Cancellation in half_b^2 - a c is the problem's own conditioning near tangency; in
        // double it costs nothing at the float inputs' scale.
        const double disc = half_b * half_b - a * c;
        if (disc >= 0.0) {
            // -half_b and -sign(half_b) sqrt(disc) have the same sign: no cancellation, and
            // the small root comes from c / q (as in sphere.hpp). q == 0 only for the double
            // root t = 0 (half_b == 0 and disc == 0).
            const double qq = -(half_b + std::copysign(std::sqrt(disc), half_b));
            const double r0 = qq / a, r1 = qq != 0.0 ? c / qq : r0;
            roots[0] = std::fmin(r0, r1);
            roots[1] = std::fmax(r0, r1);
            n = 2;
        }
    }

    for (int i = 0; i < n; ++i) {
        // Roots too large for a float lie beyond any float range end.
        const float t = float(roots[i]);
        const bool overflow = !std::isfinite(t);
        if (t > ray.tmax || (overflow && roots[i] > 0.0)) break;
        if (!(t < ray.tmin || overflow)) {
            if (out.count == 0) out.inside_before = inside;
            out.t[out.count] = t;
            out.crossing[out.count] = inside ? Crossing::exit : Crossing::enter;
            ++out.count;
        }
        inside = !inside;
    }
    if (out.count == 0) out.inside_before = inside;
    return out;
}

BoundedQuadric BoundedQuadric::clipped(const Quadric& q, float zmin, float zmax) {
    if (!(zmin < zmax))
        throw Error(ErrorCode::invalid_argument, "BoundedQuadric::clipped needs zmin < zmax, got " +
                                                     std::to_string(zmin) + " and " +
                                                     std::to_string(zmax));
    if (!coefficients_finite(q))
        throw Error(ErrorCode::invalid_argument, "BoundedQuadric::clipped: non-finite quadric");
    return {q, zmin, zmax};
}

BoundedQuadric BoundedQuadric::finite_cylinder(float radius, float zmin, float zmax) {
    return clipped(Quadric::cylinder(radius), zmin, zmax);
}

BoundedQuadric BoundedQuadric::tapered_cylinder(float s) {
    return clipped(Quadric::tapered_cylinder(s), 0.0f, 1.0f);
}

QuadricHit intersect(const BoundedQuadric& shape, const Ray& ray) {
    QuadricHit hit;
    if (!valid_input(shape.surface, ray) || !(shape.zmin <= shape.zmax)) return hit;
    const Vec3d o = widen(ray.origin), d = widen(ray.direction);

    // Side: the first root whose point lies in the slab (roots are ascending).
    const QuadricRoots roots = intersect(shape.surface, ray);
    for (int i = 0; i < roots.count; ++i) {
        const double z = o.z + double(roots.t[i]) * d.z;
        if (z >= shape.zmin && z <= shape.zmax) {
            hit.t = roots.t[i];
            hit.part = QuadricPart::side;
            break;
        }
    }

    // Caps: the plane's point must be inside the solid. The cap's own z is used exactly, so
    // the inside test sees the plane, not a rounded neighbour of it.
    struct Cap {
        float z;
        QuadricPart part;
        float outward;
    };
    for (const Cap cap : {Cap{shape.zmin, QuadricPart::bottom_cap, -1.0f},
                          Cap{shape.zmax, QuadricPart::top_cap, 1.0f}}) {
        if (!std::isfinite(cap.z) || d.z == 0.0) continue;
        const double td = (cap.z - o.z) / d.z;
        const float t = float(td);
        if (!std::isfinite(t) || !ray.contains(t) || !(t < hit.t)) continue; // side wins ties
        if (evaluate(shape.surface, {o.x + td * d.x, o.y + td * d.y, double(cap.z)}) <= 0.0) {
            hit.t = t;
            hit.part = cap.part;
            hit.normal = {0.0f, 0.0f, cap.outward};
        }
    }

    if (hit.part == QuadricPart::side) {
        const double t = hit.t;
        hit.normal =
            unit_or_zero(gradient_at(shape.surface, {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z}));
        // A singular point (the apex): no tangent plane, so face the ray. D != 0 here, since a
        // zero direction makes f constant along the ray and yields no root.
        if (hit.normal == Vec3{0, 0, 0}) hit.normal = unit_or_zero({-d.x, -d.y, -d.z});
    }
    return hit;
}

} // namespace kdpack
