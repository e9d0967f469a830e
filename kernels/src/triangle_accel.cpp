#include "kdpack/triangle_accel.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>

#include "kdpack/error.hpp"
#include "precompute_range.hpp"
#include "triangle_test.hpp"
#include "vec3d.hpp"

namespace kdpack {
namespace {

// Rounds to float and tells whether the result is finite.
bool to_float(double value, float& out) {
    out = static_cast<float>(value);
    return std::isfinite(out);
}

struct Precomputation {
    TriangleDefect defect = TriangleDefect::none;
    PrecomputedTriangle tri{};
};

// A triangle in double, where differences and products of float coordinates are (nearly)
// exact: its first vertex, edges, and normal's dominant axis k, and the plane's slopes.
struct Frame {
    TriangleDefect defect = TriangleDefect::none;
    Vec3d A, e1, e2;
    double det = 0.0, n_u = 0.0, n_v = 0.0;
    std::uint32_t k = 0, ku = 1, kv = 2;
};

Frame frame_of(Point3 a, Point3 b, Point3 c) {
    Frame f;
    if (!is_finite(a) || !is_finite(b) || !is_finite(c)) {
        f.defect = TriangleDefect::non_finite;
        return f;
    }
    f.A = widen(a);
    f.e1 = widen(b) - f.A; // B - A
    f.e2 = widen(c) - f.A; // C - A
    const Vec3d n = cross(f.e1, f.e2);
    // Dominant axis, ties to the lower axis (deterministic, as kdpack::dominant_axis).
    if (std::fabs(n[1]) > std::fabs(n[f.k])) f.k = 1;
    if (std::fabs(n[2]) > std::fabs(n[f.k])) f.k = 2;
    if (n[f.k] == 0.0) {
        f.defect = TriangleDefect::zero_area;
        return f;
    }
    f.ku = next_axis(f.k);
    f.kv = next_axis(f.ku);
    // n[k] is also the determinant of the projected edges (e1_u e2_v - e1_v e2_u).
    f.det = n[f.k];
    f.n_u = n[f.ku] / f.det; // |n_u|, |n_v| <= 1 because k is dominant
    f.n_v = n[f.kv] / f.det;
    return f;
}

// The plane's offset n_d; a sum of coordinates, it overflows float only for coordinates
// within a few times FLT_MAX.
double plane_offset(const Frame& f) {
    return f.A[f.k] + f.n_u * f.A[f.ku] + f.n_v * f.A[f.kv];
}

// The terms are derived in double and rounded to float once; only the trace-time arithmetic
// is float.
Precomputation precompute(Point3 a, Point3 b, Point3 c, std::uint32_t prim) {
    const Frame f = frame_of(a, b, c);
    if (f.defect != TriangleDefect::none) return {f.defect};
    Precomputation p;
    PrecomputedTriangle& t = p.tri;
    t.k = f.k;
    t.prim = prim;
    t.n_u = static_cast<float>(f.n_u);
    t.n_v = static_cast<float>(f.n_v);
    // beta = ((H - A) x e2)_k / det, gamma = (e1 x (H - A))_k / det, expanded to
    // linear functions of the projected hit point H. The slopes overflow only for a sliver
    // too thin for float (zero area in effect); the offsets, sums of coordinates times
    // slopes, overflow when the coordinates come within a few times FLT_MAX.
    const Vec3d& A = f.A;
    const double b_nu = f.e2[f.kv] / f.det, b_nv = -f.e2[f.ku] / f.det;
    const double c_nu = -f.e1[f.kv] / f.det, c_nv = f.e1[f.ku] / f.det;
    const bool slopes = to_float(b_nu, t.b_nu) && to_float(b_nv, t.b_nv) &&
                        to_float(c_nu, t.c_nu) && to_float(c_nv, t.c_nv);
    if (!slopes) return {TriangleDefect::zero_area};
    const bool offsets = to_float(plane_offset(f), t.n_d) &&
                         to_float(-(b_nu * A[f.ku] + b_nv * A[f.kv]), t.b_d) &&
                         to_float(-(c_nu * A[f.ku] + c_nv * A[f.kv]), t.c_d);
    if (!offsets) return {TriangleDefect::out_of_range};
    return p;
}

void require_mesh(bool condition, const std::string& what) {
    if (!condition) throw Error(ErrorCode::invalid_mesh, what);
}

// Padding lanes: finite, NaN-free terms with beta = -1 at every finite hit point, which fails
// beta >= 0 (and an infinite or NaN point fails anyway). valid_mask excludes them as well.
constexpr PrecomputedTriangle kPaddingLane{0.0f, 0.0f, 0.0f, 0.0f, 0.0f,        -1.0f,
                                           0.0f, 0.0f, 0.0f, 0u,   kInvalidPrim};

template <int M>
void set_lane(TriangleBlock<M>& block, int i, const PrecomputedTriangle& t) {
    block.n_u[i] = t.n_u;
    block.n_v[i] = t.n_v;
    block.n_d[i] = t.n_d;
    block.b_nu[i] = t.b_nu;
    block.b_nv[i] = t.b_nv;
    block.b_d[i] = t.b_d;
    block.c_nu[i] = t.c_nu;
    block.c_nv[i] = t.c_nv;
    block.c_d[i] = t.c_d;
    block.prim[i] = t.prim;
}

} // namespace

TriangleDefect classify_triangle(Point3 a, Point3 b, Point3 c) {
    return precompute(a, b, c, 0).defect;
}

std::optional<PrecomputedTriangle> precompute_triangle(Point3 a, Point3 b, Point3 c,
                                                       std::uint32_t prim) {
    const Precomputation p = precompute(a, b, c, prim);
    if (p.defect != TriangleDefect::none) return std::nullopt;
    return p.tri;
}

float normal_k(Point3 a, Point3 b, Point3 c) {
    const Frame f = frame_of(a, b, c);
    return f.defect == TriangleDefect::none ? static_cast<float>(f.det) : 0.0f;
}

std::optional<TrianglePlane> triangle_plane(Point3 a, Point3 b, Point3 c) {
    const Frame f = frame_of(a, b, c);
    if (f.defect != TriangleDefect::none) return std::nullopt;
    TrianglePlane plane{static_cast<float>(f.n_u), static_cast<float>(f.n_v), 0.0f, f.k};
    if (!to_float(plane_offset(f), plane.n_d)) return std::nullopt;
    return plane;
}

namespace detail {

void require_valid_mesh(const MeshView& mesh) {
    require_mesh(mesh.positions.size() % 3 == 0, "position count " +
                                                     std::to_string(mesh.positions.size()) +
                                                     " is not a multiple of 3");
    require_mesh(mesh.indices.size() % 3 == 0,
                 "index count " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
    require_mesh(mesh.triangle_count() < kInvalidPrim, "too many triangles for 32-bit ids");
    const std::size_t vertices = mesh.vertex_count();
    // The message is built only for the bad index (building it for every index was 60 % of
    // this function's instructions).
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= vertices)
            require_mesh(false, "index " + std::to_string(mesh.indices[i]) + " of triangle " +
                                    std::to_string(i / 3) + " is out of range (" +
                                    std::to_string(vertices) + " vertices)");
}

void precompute_range(const MeshView& mesh, std::size_t first, std::size_t last,
                      std::vector<PrecomputedTriangle>& out, PrecomputeReport& counts) {
    counts.input += last - first;
    for (std::size_t tri = first; tri < last; ++tri) {
        const Precomputation p = precompute(mesh.corner(tri, 0), mesh.corner(tri, 1),
                                            mesh.corner(tri, 2), static_cast<std::uint32_t>(tri));
        switch (p.defect) {
        case TriangleDefect::none:
            out.push_back(p.tri);
            ++counts.kept;
            break;
        case TriangleDefect::zero_area:
            ++counts.zero_area;
            break;
        case TriangleDefect::non_finite:
            ++counts.non_finite;
            break;
        case TriangleDefect::out_of_range:
            ++counts.out_of_range;
            break;
        }
    }
}

} // namespace detail

std::vector<PrecomputedTriangle> precompute_mesh(const MeshView& mesh, PrecomputeReport* report) {
    detail::require_valid_mesh(mesh);
    PrecomputeReport counts;
    std::vector<PrecomputedTriangle> out;
    out.reserve(mesh.triangle_count());
    detail::precompute_range(mesh, 0, mesh.triangle_count(), out, counts);
    if (report != nullptr) *report = counts;
    return out;
}

bool intersect(const PrecomputedTriangle& tri, const Ray& ray, Hit& hit) {
    return intersect_precomputed(tri, ray, hit);
}

template <int M>
std::size_t append_blocks(TriangleBlockVector<M>& out, std::span<const PrecomputedTriangle> tris) {
    return detail::append_grouped_by_axis(
        out, tris, [](const PrecomputedTriangle& t) { return t.k; },
        [](TriangleBlock<M>& block) {
            for (int i = 0; i < M; ++i)
                set_lane(block, i, kPaddingLane);
        },
        set_lane<M>);
}

template std::size_t append_blocks<4>(TriangleBlockVector<4>&,
                                      std::span<const PrecomputedTriangle>);
template std::size_t append_blocks<8>(TriangleBlockVector<8>&,
                                      std::span<const PrecomputedTriangle>);
template std::size_t append_blocks<16>(TriangleBlockVector<16>&,
                                       std::span<const PrecomputedTriangle>);

TriangleSoA TriangleSoA::build(const MeshView& mesh) {
    TriangleSoA soa;
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(mesh, &soa.report);
    for (AlignedVector<float>* term : {&soa.n_u, &soa.n_v, &soa.n_d, &soa.b_nu, &soa.b_nv, &soa.b_d,
                                       &soa.c_nu, &soa.c_nv, &soa.c_d})
        term->reserve(tris.size());
    soa.k.reserve(tris.size());
    soa.prim.reserve(tris.size());
    for (const PrecomputedTriangle& t : tris) {
        soa.n_u.push_back(t.n_u);
        soa.n_v.push_back(t.n_v);
        soa.n_d.push_back(t.n_d);
        soa.b_nu.push_back(t.b_nu);
        soa.b_nv.push_back(t.b_nv);
        soa.b_d.push_back(t.b_d);
        soa.c_nu.push_back(t.c_nu);
        soa.c_nv.push_back(t.c_nv);
        soa.c_d.push_back(t.c_d);
        soa.k.push_back(t.k);
        soa.prim.push_back(t.prim);
    }
    return soa;
}

} // namespace kdpack
