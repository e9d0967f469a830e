// Planar polygons with n vertices, convex or concave: normal, area, point-in-polygon and
// ray-polygon intersection.
//
// A polygon is its vertex loop (either winding, closed implicitly: the last vertex connects
// to the first), assumed planar. Its normal is Newell's (Sutherland, Sproull & Schumacker,
// "A characterization of ten hidden-surface algorithms", 1974): the sum over edges of
// (y_i - y_j)(z_i + z_j) etc., which for a planar loop is twice its area along the
// right-hand-rule normal and stays well defined for concave loops and collinear vertices.
// Area and containment work in 2-D after dropping the normal's dominant axis k (x -> YZ,
// y -> ZX, z -> XY, as for triangles): the shoelace sum there is the area projected along k,
// scaled back to 3-D by |N| / |N_k|. Containment uses the crossing number (even-odd rule).
// Every loop runs on coordinates relative to the first vertex, so results do not lose
// precision when the polygon is far from the origin. Tolerances: docs/numerics.md.
#pragma once

#include <optional>
#include <span>

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// Newell's normal of the loop: direction by the right-hand rule over the vertex order,
/// length twice the area for a planar loop. Zero for fewer than 3 vertices or a zero-area
/// loop; not finite if a vertex is not finite.
Vec3 newell_normal(std::span<const Point3> vertices);

/// Signed area of the loop projected along `axis` (0, 1, 2) onto the plane of the two other
/// axes in cyclic order (x -> YZ, y -> ZX, z -> XY), by the shoelace sum; positive when the
/// loop turns counter-clockwise seen from +axis. Zero for fewer than 3 vertices.
float projected_signed_area(std::span<const Point3> vertices, int axis);

/// Area in 3-D: the shoelace area along the dominant axis k of Newell's normal N, scaled by
/// |N| / |N_k| (the inverse of the projection's foreshortening). 0 for degenerate loops
/// (fewer than 3 vertices, zero area) and for non-finite vertices.
float area(std::span<const Point3> vertices);

/// Point-in-polygon test in the plane that drops `axis` (the loop and `p` are both projected
/// along it; p's own coordinate on that axis is ignored). Even-odd rule: self-intersecting
/// loops have even-odd "holes"; for simple loops it equals the nonzero winding rule.
/// Boundary rule (half-open, like rasterisation's top-left rule): with (u, v) the projected
/// coordinates, a boundary point counts as inside iff the point moved by an infinitesimal
/// (+du, +dv), 0 < dv << du, is inside. So of two polygons sharing an edge (projected along
/// the same axis), exactly one claims each point of it, as long as the orientation of the
/// point against the edge is computed exactly (near an edge, rounding decides). False for
/// fewer than 3 vertices and for non-finite input.
bool contains_projected(std::span<const Point3> vertices, int axis, Point3 p);

/// A ray-polygon hit: parameter t and the hit point ray.at(t).
struct PolygonHit {
    float t;
    Point3 point;
};

/// Ray-polygon intersection within [ray.tmin, ray.tmax]: the plane through the first vertex
/// with Newell's normal (as in the triangle kernel: t = (V0 - O).N / (D.N), parallel rays
/// never hit), then contains_projected along the normal's dominant axis. No hit for
/// degenerate polygons (fewer than 3 vertices, zero area, non-finite vertices) and
/// non-finite rays; a returned t and point are finite.
std::optional<PolygonHit> intersect(std::span<const Point3> vertices, const Ray& ray);

} // namespace kdpack
