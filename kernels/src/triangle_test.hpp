// The scalar projection test on Wald's precomputed terms, inline: the one implementation
// behind the public reference kdpack::intersect(const PrecomputedTriangle&, ...)
// (triangle_accel.cpp) and the single-ray traversal's leaves (kd_traverse.cpp), which test
// the tree's shared triangles one at a time. Include it only in TUs compiled with
// -ffp-contract=off (or without FMA): a contracted a * b + c would round differently from the
// SIMD kernels.
#pragma once

#include <cfloat>
#include <cmath>

#include "kdpack/triangle_accel.hpp"

namespace kdpack {

/// The contract of kdpack::intersect(const PrecomputedTriangle&, const Ray&, Hit&). The
/// operation order is part of it: the SIMD kernels in simd/triangle_kernels.hpp repeat it
/// operation for operation, and every TU that runs it is compiled with -ffp-contract=off, so
/// all produce bit-identical t, u, v.
inline bool intersect_precomputed(const PrecomputedTriangle& tri, const Ray& ray, Hit& hit) {
    const ProjectedRay r = project(ray.origin, ray.direction, tri.k);
    // Division rather than a reciprocal: one rounding, and 0 (parallel ray) gives inf/NaN,
    // which the window or the edge tests below reject.
    const PlaneDistance plane = plane_distance(r, tri.n_u, tri.n_v, tri.n_d);
    const float t = plane.num / plane.denom;
    // |denom| <= FLT_MAX rejects non-finite directions: any inf component makes denom inf or
    // NaN (its coefficient is 1 or |n_u|, |n_v| <= 1, and 0 * inf is NaN), and without this
    // check an infinite D_k would give t = num / inf = 0 and a bogus hit at the origin.
    if (!(t >= ray.tmin && t <= ray.tmax && t < hit.t && std::fabs(plane.denom) <= FLT_MAX))
        return false;

    // A non-finite origin or an infinite t makes the hit point infinite or NaN, which fails
    // an edge test (both edge equations have a non-zero coefficient), so a reported hit is
    // always finite.
    const float hu = r.ou + t * r.du;
    const float hv = r.ov + t * r.dv;
    const float beta = (tri.b_nu * hu + tri.b_nv * hv) + tri.b_d;
    const float gamma = (tri.c_nu * hu + tri.c_nv * hv) + tri.c_d;
    if (!(beta >= 0.0f && gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
    hit = {t, beta, gamma, tri.prim};
    return true;
}

} // namespace kdpack
