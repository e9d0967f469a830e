// Perfect splits (Havran 2001; Wald & Havran 2006, section 4.3): a triangle that straddles a
// split plane is clipped to each child's voxel, and the child's events come from the bounds
// of the clipped polygon rather than from the triangle's box. This removes references in
// voxels that the triangle's box overlaps but the triangle itself does not.
#include <algorithm>
#include <array>
#include <cmath>

#include "kd_build_tree.hpp"
#include "vec3d.hpp"

namespace kdpack::detail {
namespace {

// A triangle clipped by six planes has at most 3 + 6 vertices.
constexpr int kMaxPolygon = 9;

struct Polygon {
    std::array<Vec3d, kMaxPolygon> v;
    int size = 0;
};

// Sutherland-Hodgman against one axis-aligned plane: keeps the points with
// c[axis] >= plane (keep_above) or <= plane. The boundary is inclusive, so a triangle that
// only touches the plane keeps the touching point. Intersection points get c[axis] = plane
// exactly, so a polygon lying in a coordinate plane stays exactly in it.
Polygon clip_against(const Polygon& in, int axis, double plane, bool keep_above) {
    Polygon out;
    const auto inside = [&](const Vec3d& p) {
        return keep_above ? p[axis] >= plane : p[axis] <= plane;
    };
    for (int i = 0; i < in.size; ++i) {
        const Vec3d& cur = in.v[i];
        const Vec3d& next = in.v[(i + 1) % in.size];
        const bool cur_in = inside(cur), next_in = inside(next);
        if (cur_in) out.v[out.size++] = cur;
        if (cur_in != next_in) {
            const double t = (plane - cur[axis]) / (next[axis] - cur[axis]);
            Vec3d p = cur + t * (next - cur);
            p[axis] = plane;
            out.v[out.size++] = p;
        }
    }
    return out;
}

// Outward rounding of the double bounds keeps the float box conservative.
float round_down(double d) {
    float f = static_cast<float>(d);
    if (static_cast<double>(f) > d) f = std::nextafter(f, -kInfinity);
    return f;
}
float round_up(double d) {
    float f = static_cast<float>(d);
    if (static_cast<double>(f) < d) f = std::nextafter(f, kInfinity);
    return f;
}

} // namespace

Box3 clip_triangle_to_box(Point3 a, Point3 b, Point3 c, const Box3& voxel) {
    Box3 tri_box;
    tri_box.extend(a);
    tri_box.extend(b);
    tri_box.extend(c);
    const Box3 overlap = intersection(tri_box, voxel);
    if (overlap.empty()) return {};
    if (overlap == tri_box) return tri_box; // the triangle lies inside: nothing to clip

    Polygon poly;
    for (const Point3& p : {a, b, c})
        poly.v[poly.size++] = widen(p);
    for (int axis = 0; axis < 3 && poly.size > 0; ++axis) {
        if (tri_box.lo[axis] < voxel.lo[axis])
            poly = clip_against(poly, axis, voxel.lo[axis], /*keep_above=*/true);
        if (poly.size > 0 && tri_box.hi[axis] > voxel.hi[axis])
            poly = clip_against(poly, axis, voxel.hi[axis], /*keep_above=*/false);
    }
    if (poly.size == 0) return {};

    Vec3d lo = poly.v[0], hi = poly.v[0];
    for (int i = 1; i < poly.size; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], poly.v[i][k]);
            hi[k] = std::max(hi[k], poly.v[i][k]);
        }
    const Box3 clipped{{round_down(lo[0]), round_down(lo[1]), round_down(lo[2])},
                       {round_up(hi[0]), round_up(hi[1]), round_up(hi[2])}};
    return intersection(clipped, voxel);
}

std::array<Box3, 2> clip_triangle_to_children(Point3 a, Point3 b, Point3 c,
                                              const std::array<Box3, 2>& children) {
    std::array<Box3, 2> boxes = {clip_triangle_to_box(a, b, c, children[0]),
                                 clip_triangle_to_box(a, b, c, children[1])};
    if (boxes[0].empty() && boxes[1].empty()) {
        // Only possible through rounding for a triangle touching the voxel; keep it on both
        // sides rather than lose it.
        Box3 tri_box;
        for (const Point3& p : {a, b, c})
            tri_box.extend(p);
        for (int s = 0; s < 2; ++s)
            boxes[s] = intersection(tri_box, children[s]);
    }
    return boxes;
}

} // namespace kdpack::detail
