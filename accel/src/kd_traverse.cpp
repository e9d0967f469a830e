// Single-ray kd-tree traversal entry points; the traversal itself is kd_traverse_impl.hpp.
// This file instantiates the triangle-only traversals; kd_traverse_spheres.cpp those that also
// test spheres.
#include "kd_traverse_impl.hpp"

namespace kdpack {

KDPACK_SPHERE_TRAVERSALS(extern template)

namespace {

/// The caller's record of a traversal's closest hit on the primitive of reference closest.prim.
Hit final_hit(const KdTree& tree, const Ray& ray, const Hit& closest) {
    const KdTree::Identity id = tree.identify(closest.prim, ray.origin, ray.direction, closest.t);
    return {closest.t, closest.u, closest.v, id.prim, id.geom, id.Ng};
}

} // namespace

bool KdTree::intersect(Ray& ray, Hit& hit) const {
    Hit closest;
    if (!traverse<false, false>(ray, closest, nullptr)) return false;
    hit = final_hit(*this, ray, closest);
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray) const {
    Hit scratch;
    return traverse<true, false>(ray, scratch, nullptr);
}

bool KdTree::intersect(Ray& ray, Hit& hit, TraversalStats& stats) const {
    Hit closest;
    if (!traverse<false, true>(ray, closest, &stats)) return false;
    hit = final_hit(*this, ray, closest);
    ray.tmax = closest.t;
    return true;
}

bool KdTree::occluded(const Ray& ray, TraversalStats& stats) const {
    Hit scratch;
    return traverse<true, true>(ray, scratch, &stats);
}

} // namespace kdpack
