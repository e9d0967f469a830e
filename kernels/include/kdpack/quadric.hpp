// General implicit quadrics and quadric shapes clipped to a z slab, scalar.
//
// A quadric is the zero set of
//   f(x, y, z) = A x^2 + B y^2 + C z^2 + D xy + E xz + F yz + G x + H y + I z + J,
// with the convention that f < 0 is the inside. On the ray, f(O + tD) = a t^2 + b t + c with
//   a = the quadratic part of f evaluated at D,  b = grad f(O) . D,  c = f(O),
// solved with the cancellation-free q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2, t = q/a, t = c/q
// (Numerical Recipes 5.6; the same form as sphere.hpp), with a == 0 (linear) and a == b == 0
// (constant) handled explicitly. The substitution and the solve run in double: products of
// floats are exact in double, and the 29 extra bits absorb the cancellation that evaluating f
// at a distant ray origin causes (see docs/numerics.md, "Quadrics").
//
// A general quadric is not convex (a hyperboloid of one sheet, a double cone), so the result
// is up to two roots with their crossing direction rather than an Interval. BoundedQuadric is
// the solid {f <= 0} cut by the slab zmin <= z <= zmax: its surface is the quadric's side
// inside the slab plus the caps, the parts of the planes z = zmin and z = zmax inside f <= 0
// (the discs closing a finite cylinder, a frustum, a paraboloid bowl...).
//
// All shapes are in their object frame (axes along z, centred at the origin unless stated);
// transform rays into that frame to place them.
#pragma once

#include <array>
#include <cstdint>

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// f(p) = xx x^2 + yy y^2 + zz z^2 + xy xy + xz xz + yz yz + x x + y y + z z + k
/// (coefficients A..J in that order); inside is f < 0. The named constructors throw
/// kdpack::Error (invalid_argument) for non-finite or non-positive size parameters.
struct Quadric {
    float xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0, x = 0, y = 0, z = 0, k = 0;

    /// |p - center|^2 - r^2.
    static Quadric sphere(Point3 center, float radius);
    /// x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 for semi-axes (a, b, c).
    static Quadric ellipsoid(Vec3 semi_axes);
    /// Infinite circular cylinder about the z axis: x^2 + y^2 - r^2.
    static Quadric cylinder(float radius);
    /// Infinite double cone, apex at the origin, axis z: x^2 + y^2 - (slope z)^2
    /// (slope = radius gained per unit of z).
    static Quadric cone(float slope);
    /// Elliptic paraboloid opening towards +z, vertex at the origin: x^2/a^2 + y^2/b^2 - z.
    static Quadric elliptic_paraboloid(float a, float b);
    /// Hyperboloid of one sheet, x^2/a^2 + y^2/b^2 - z^2/c^2 - 1 (waist ellipse a, b at z = 0).
    static Quadric hyperboloid_one_sheet(Vec3 semi_axes);
    /// Hyperboloid of two sheets, x^2/a^2 + y^2/b^2 - z^2/c^2 + 1 (vertices at z = +-c; the
    /// inside, f < 0, is the two solid bowls).
    static Quadric hyperboloid_two_sheets(Vec3 semi_axes);
    /// The surface x^2 + y^2 = (1 + (s - 1) z)^2: radius 1 at z = 0 and s at z = 1 (s = 1 a
    /// cylinder, s = 0 a cone with its apex at z = 1). Requires s >= 0. Unclipped; see
    /// BoundedQuadric::tapered_cylinder for the capped solid.
    static Quadric tapered_cylinder(float s);

    /// f(p), evaluated in double.
    double value(Point3 p) const;
    /// grad f(p), evaluated in double and rounded; points outwards (towards f > 0).
    Vec3 gradient(Point3 p) const;
};

/// Unit outward normal, the normalised gradient. Returns the zero vector where the gradient
/// vanishes or is not finite (a singular point such as a cone's apex): callers choose there.
Vec3 quadric_normal(const Quadric& q, Point3 p);

/// How the ray crosses the surface at a root: `enter` goes from f > 0 into f < 0.
enum class Crossing : std::uint8_t { enter, exit };

/// The roots of f(O + tD) = 0 inside [ray.tmin, ray.tmax], ascending. Crossings alternate, so
/// `inside_before` plus the crossings give the inside/outside state along the whole range.
/// A tangent ray reports its double root twice (enter then exit from outside, exit then enter
/// from inside), like the one-point Interval of a tangent sphere.
struct QuadricRoots {
    std::array<float, 2> t{kInfinity, kInfinity};
    std::array<Crossing, 2> crossing{Crossing::enter, Crossing::enter};
    int count = 0;
    /// Whether the ray is inside (f < 0) on the part of the range before t[0], or on the whole
    /// range when count == 0.
    bool inside_before = false;
};

/// All roots of the quadric along the ray within its range. Defined results: count = 0 (and
/// inside_before = false) for non-finite coefficients or ray, or a NaN or empty range; roots
/// beyond the float range are dropped; a ray along which f is constant (zero direction, or a
/// ray parallel to a cylinder's axis) has no roots and inside_before = f(O) < 0, even if it
/// lies in the surface.
QuadricRoots intersect(const Quadric& q, const Ray& ray);

/// Which part of a BoundedQuadric a hit is on.
enum class QuadricPart : std::uint8_t { none, side, bottom_cap, top_cap };

/// First hit on a BoundedQuadric: t, unit outward normal, and the part. On a miss valid() is
/// false (part == none, t == inf).
struct QuadricHit {
    float t = kInfinity;
    Vec3 normal{0, 0, 0};
    QuadricPart part = QuadricPart::none;

    constexpr bool valid() const { return part != QuadricPart::none; }
};

/// The solid {f <= 0} cut by the slab zmin <= z <= zmax. An infinite bound has no cap (so
/// clipped(q, -inf, inf) is the whole quadric with shape-level hits). A cap that degenerates to
/// a point (a cone's apex, a paraboloid's vertex) can only be hit at that point; an empty one
/// (the plane misses the solid) never.
struct BoundedQuadric {
    Quadric surface;
    float zmin = 0, zmax = 0;

    /// `q` cut by zmin <= z <= zmax; throws kdpack::Error unless zmin < zmax (infinite ends
    /// allowed, NaN not).
    static BoundedQuadric clipped(const Quadric& q, float zmin, float zmax);
    /// Closed cylinder of the given radius about the z axis between zmin and zmax.
    static BoundedQuadric finite_cylinder(float radius, float zmin, float zmax);
    /// Quadric::tapered_cylinder(s) for 0 <= z <= 1, closed by the disc of radius 1 at z = 0
    /// and, when s > 0, the disc of radius s at z = 1 (s = 0: a closed cone, apex at z = 1).
    static BoundedQuadric tapered_cylinder(float s);
};

/// The first hit in [ray.tmin, ray.tmax] on the side (roots with zmin <= z <= zmax) or on a
/// cap (the plane's point with f <= 0). Side wins a tie with a cap (the rim). Where the side's
/// gradient vanishes (a cone's apex) the normal is taken to face the ray, -D / |D|. Bad input
/// (as for the Quadric overload, or !(zmin <= zmax)) is a miss.
QuadricHit intersect(const BoundedQuadric& shape, const Ray& ray);

} // namespace kdpack
