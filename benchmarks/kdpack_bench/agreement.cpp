#include "agreement.hpp"

#include <algorithm>
#include <cmath>

namespace kdpack::bench {

namespace {

constexpr std::size_t kExamples = 8;

void note_example(Agreement& a, std::size_t i) {
    if (a.examples.size() < kExamples) a.examples.push_back(i);
}

/// The distance of the unit normals along `a` and `b`, in double; infinite unless both are
/// finite and non-zero.
double normal_error(Vec3 a, Vec3 b) {
    const auto unit = [](Vec3 n, double(&out)[3]) {
        const double x = n.x, y = n.y, z = n.z, len = std::sqrt(x * x + y * y + z * z);
        if (!(len > 0.0 && std::isfinite(len))) return false;
        out[0] = x / len;
        out[1] = y / len;
        out[2] = z / len;
        return true;
    };
    double ua[3], ub[3];
    if (!unit(a, ua) || !unit(b, ub)) return INFINITY;
    const double dx = ua[0] - ub[0], dy = ua[1] - ub[1], dz = ua[2] - ub[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

} // namespace

TraceResults TraceResults::from_hits(std::span<const Hit> hits) {
    TraceResults r(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i)
        r.set_closest(i, hits[i].valid(), hits[i]);
    return r;
}

double Agreement::mismatch_fraction() const {
    if (rays == 0) return 0.0;
    return static_cast<double>(hit_mismatch + prim_mismatch + geom_mismatch) /
           static_cast<double>(rays);
}

void Agreement::merge_worst(const Agreement& other) {
    hit_mismatch = std::max(hit_mismatch, other.hit_mismatch);
    prim_mismatch = std::max(prim_mismatch, other.prim_mismatch);
    prim_ties = std::max(prim_ties, other.prim_ties);
    geom_mismatch = std::max(geom_mismatch, other.geom_mismatch);
    max_rel_t_err = std::max(max_rel_t_err, other.max_rel_t_err);
    max_ng_err = std::max(max_ng_err, other.max_ng_err);
    if (examples.empty()) examples = other.examples;
}

Agreement compare(std::span<const Ray> rays, const TraceResults& reference,
                  const TraceResults& candidate, bool closest_hit, const Tolerance& tolerance) {
    Agreement a;
    a.rays = rays.size();
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const bool ref_hit = reference.hit(i);
        if (ref_hit != candidate.hit(i)) {
            ++a.hit_mismatch;
            note_example(a, i);
            continue;
        }
        if (!closest_hit || !ref_hit) continue;
        const double ta = reference.t[i];
        const double tb = candidate.t[i];
        const double diff = std::fabs(ta - tb);
        const double scale = std::max(std::fabs(ta), std::fabs(tb));
        const double length =
            std::sqrt(static_cast<double>(dot(rays[i].direction, rays[i].direction)));
        const double allowed =
            tolerance.relative * scale + (length > 0.0 ? tolerance.absolute / length : 0.0);
        if (reference.prim[i] != candidate.prim[i]) {
            if (diff > allowed) {
                ++a.prim_mismatch;
                note_example(a, i);
                continue;
            }
            ++a.prim_ties;
        } else if (reference.geom[i] != candidate.geom[i]) {
            ++a.geom_mismatch;
            note_example(a, i);
            continue;
        } else {
            a.max_ng_err = std::max(a.max_ng_err, normal_error(reference.ng[i], candidate.ng[i]));
        }
        // NaN distances (never expected) count as an infinite error rather than vanishing.
        const double rel = scale > 0.0 ? diff / scale : diff;
        a.max_rel_t_err = std::isnan(rel) ? INFINITY : std::max(a.max_rel_t_err, rel);
    }
    return a;
}

} // namespace kdpack::bench
