// Triangles prepared for fast ray tests: Wald's precomputed projection terms.
//
// Follows I. Wald, "Realtime Ray Tracing and Interactive Global Illumination" (PhD thesis,
// 2004), ch. 7: each triangle is projected onto the coordinate plane orthogonal to its
// dominant normal axis k, and the plane equation and the two 2-D edge equations that yield
// the barycentric coordinates are stored pre-divided. At trace time a test costs one
// division and a few multiply-adds, with no cross products.
//
// Three storage forms share the same terms:
//   PrecomputedTriangle   one triangle (array of structures, used by the scalar reference);
//   TriangleSoA           one 64-byte aligned array per term for a whole mesh;
//   TriangleBlock<M>      AoSoA blocks of M triangles sharing one projection axis k, so that
//                         "one ray x M triangles" needs no per-lane axis shuffles (Mitsuba's
//                         and Embree's reason for k-uniform leaf blocks).
// Degenerate triangles (zero area, NaN/Inf vertices) are rejected at precompute time and
// counted; they never reach a kernel. Byte maps: docs/data_layout.md; numerics:
// docs/numerics.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "kdpack/aligned_vector.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

namespace kdpack {

/// Wald's projection-test terms of one triangle (Wald 2004, "Realtime ray tracing and
/// interactive global illumination", ch. 7). With ku = (k+1) mod 3 and kv = (k+2) mod 3:
///   plane     X_k + n_u X_ku + n_v X_kv = n_d
///   beta  = b_nu H_ku + b_nv H_kv + b_d   (weight of vertex B)
///   gamma = c_nu H_ku + c_nv H_kv + c_d   (weight of vertex C)
/// where H is the hit point. The terms are computed in double and rounded once to float.
struct PrecomputedTriangle {
    float n_u, n_v, n_d;
    float b_nu, b_nv, b_d;
    float c_nu, c_nv, c_d;
    std::uint32_t k;    ///< projection axis: the normal's dominant axis (0, 1, 2 = x, y, z)
    std::uint32_t prim; ///< the caller's primitive id
};
static_assert(sizeof(PrecomputedTriangle) == 44);

/// The axis following `axis` cyclically (x -> y -> z -> x); the u axis of projection k.
constexpr std::uint32_t next_axis(std::uint32_t axis) {
    return axis == 2 ? 0 : axis + 1;
}

/// A ray's origin and direction seen through projection axis k: components k, ku, kv.
struct ProjectedRay {
    float ok, ou, ov, dk, du, dv;
};

/// `origin` and `direction` through projection axis k. Arrays, not Point3::operator[] (a
/// chain of selects on the axis): indexed loads.
[[gnu::always_inline]] inline ProjectedRay project(Point3 origin, Vec3 direction, std::uint32_t k) {
    const std::uint32_t ku = next_axis(k), kv = next_axis(ku);
    const float org[3] = {origin.x, origin.y, origin.z};
    const float dir[3] = {direction.x, direction.y, direction.z};
    return {org[k], org[ku], org[kv], dir[k], dir[ku], dir[kv]};
}

/// Where a ray meets the plane X_k + n_u X_ku + n_v X_kv = n_d: t = num / denom (denom 0
/// for a parallel ray).
struct PlaneDistance {
    float num, denom;
};

/// The distance of `r`'s origin to the plane (n_u, n_v, n_d) along its direction. Its error
/// depends on the magnitudes of the origin and of n_d, not on the extent of the triangle the
/// plane came from. The operation order is part of the contract of both the projection and
/// the watertight test: the SIMD kernels repeat it.
[[gnu::always_inline]] inline PlaneDistance plane_distance(const ProjectedRay& r, float n_u,
                                                           float n_v, float n_d) {
    return {((n_d - r.ok) - n_u * r.ou) - n_v * r.ov, (r.dk + n_u * r.du) + n_v * r.dv};
}

/// Why a triangle cannot be precomputed.
enum class TriangleDefect {
    none,
    /// The normal is zero in double precision (collinear or coincident vertices), or the
    /// area is so small that the edge terms (which divide by it) overflow float.
    zero_area,
    /// A vertex coordinate is NaN or infinite.
    non_finite,
    /// The vertices are finite, but the plane or edge offsets (n_d, b_d, c_d: sums of
    /// coordinates) overflow float: coordinates within a factor of about 3 of FLT_MAX.
    out_of_range,
};

/// The defect of triangle (a, b, c), or TriangleDefect::none.
TriangleDefect classify_triangle(Point3 a, Point3 b, Point3 c);

/// The terms of triangle (a, b, c) with primitive id `prim`; nullopt when it is defective.
std::optional<PrecomputedTriangle> precompute_triangle(Point3 a, Point3 b, Point3 c,
                                                       std::uint32_t prim);

/// The plane X_k + n_u X_ku + n_v X_kv = n_d of a triangle alone, the terms n_u, n_v, n_d, k
/// of its PrecomputedTriangle (the same values).
struct TrianglePlane {
    float n_u, n_v, n_d;
    std::uint32_t k;
};

/// The plane of triangle (a, b, c); nullopt for NaN/Inf vertices, a normal that is zero in
/// double, or an n_d that overflows float. Unlike precompute_triangle it does not need the
/// edge terms, so it accepts slivers too thin for them.
std::optional<TrianglePlane> triangle_plane(Point3 a, Point3 b, Point3 c);

/// Component k (the projection axis of its PrecomputedTriangle) of the normal
/// (b - a) x (c - a) of triangle (a, b, c), computed in double and rounded to float once; 0
/// for a triangle precompute_triangle rejects as zero_area or non_finite.
float normal_k(Point3 a, Point3 b, Point3 c);

/// Embree's unnormalised geometric normal (b - a) x (c - a) of a precomputed triangle, from
/// its slopes and the normal's component on axis k (normal_k): n_k on axis k, n_u * n_k and
/// n_v * n_k on axes k+1 and k+2 (mod 3). Each component lies within 3 float roundings of the
/// exact cross product's (docs/numerics.md, "Geometric normal").
inline Vec3 geometric_normal(const PrecomputedTriangle& tri, float n_k) {
    // Chosen per component rather than stored through run-time indices: GCC put such stores
    // on the stack and read the Vec3 back with one wider load, which the CPU cannot forward
    // from several smaller stores (a stall at every hit).
    const float n_u = tri.n_u * n_k, n_v = tri.n_v * n_k;
    switch (tri.k) {
    case 0:
        return {n_k, n_u, n_v};
    case 1:
        return {n_v, n_k, n_u};
    default:
        return {n_u, n_v, n_k};
    }
}

/// What precomputing a mesh did: triangles in, triangles kept, and the rejected ones by
/// defect (input == kept + zero_area + non_finite + out_of_range).
struct PrecomputeReport {
    std::size_t input = 0, kept = 0, zero_area = 0, non_finite = 0, out_of_range = 0;
};

/// The terms of every non-defective triangle of `mesh` in primitive order (prim = index of
/// the triangle in the mesh). Throws kdpack::Error (invalid_mesh) when an index is out of
/// range or a buffer's length is not a multiple of 3.
std::vector<PrecomputedTriangle> precompute_mesh(const MeshView& mesh, PrecomputeReport* report);

/// Scalar reference of the precomputed test: if the ray hits within
/// [ray.tmin, ray.tmax] and strictly before hit.t, set hit = {t, u, v, prim} and return true.
/// Edges are inclusive (beta >= 0, gamma >= 0, beta + gamma <= 1). A ray parallel to the
/// plane, a NaN/Inf origin, direction or window, or a hit point outside float range is a
/// miss; a reported hit is finite.
/// This exact sequence of float operations is what every SIMD kernel reproduces.
bool intersect(const PrecomputedTriangle& tri, const Ray& ray, Hit& hit);

/// M-wide AoSoA block of triangles; all lanes share one projection axis k. Lane i is a real
/// triangle iff bit i of valid_mask is set; padding lanes hold terms that can never hit
/// (beta = -1 for every finite hit point) and prim = kInvalidPrim.
template <int M>
struct alignas(kSimdAlignment) TriangleBlock {
    static_assert(M == 4 || M == 8 || M == 16, "blocks match the SIMD widths 4, 8, 16");
    static constexpr int width = M;
    float n_u[M], n_v[M], n_d[M];
    float b_nu[M], b_nv[M], b_d[M];
    float c_nu[M], c_nv[M], c_d[M];
    std::uint32_t prim[M];
    std::uint32_t k;
    std::uint32_t valid_mask;
    // The compiler pads to the next multiple of 64 bytes (see docs/data_layout.md).

    /// Lane i as a PrecomputedTriangle (padding lanes included).
    PrecomputedTriangle lane(int i) const {
        return {n_u[i],  n_v[i],  n_d[i], b_nu[i], b_nv[i], b_d[i],
                c_nu[i], c_nv[i], c_d[i], k,       prim[i]};
    }
    /// Number of real lanes.
    int count() const { return __builtin_popcount(valid_mask); }
};
static_assert(sizeof(TriangleBlock<4>) == 192 && alignof(TriangleBlock<4>) == 64);
static_assert(sizeof(TriangleBlock<8>) == 384 && alignof(TriangleBlock<8>) == 64);
static_assert(sizeof(TriangleBlock<16>) == 704 && alignof(TriangleBlock<16>) == 64);

/// A 64-byte aligned array of blocks.
template <int M>
using TriangleBlockVector = AlignedVector<TriangleBlock<M>>;

namespace detail {

/// Appends M-wide blocks (TriangleBlock, WatertightBlock) for the triangles of `tris`, grouped
/// by their projection axis `axis(tri)` (groups in order k = 0, 1, 2, input order kept within
/// a group), so that a block's lanes share one projection. `pad(block)` gives every lane of a
/// new block terms that can never hit; `set(block, lane, tri)` stores a triangle. Returns how
/// many blocks were appended.
template <class Block, class Range, class Axis, class Pad, class Set>
std::size_t append_grouped_by_axis(AlignedVector<Block>& out, Range&& tris, Axis axis, Pad pad,
                                   Set set) {
    const std::size_t before = out.size();
    for (std::uint32_t k = 0; k < 3; ++k) {
        int lane = Block::width; // no open block for this k yet
        for (const auto& tri : tris) {
            if (axis(tri) != k) continue;
            if (lane == Block::width) {
                Block& block = out.emplace_back();
                pad(block);
                block.k = k;
                block.valid_mask = 0;
                lane = 0;
            }
            set(out.back(), lane, tri);
            out.back().valid_mask |= 1u << lane;
            ++lane;
        }
    }
    return out.size() - before;
}

} // namespace detail

/// Appends k-uniform blocks for `tris` (any mix of k): triangles are grouped by k (groups in
/// order k = 0, 1, 2, input order kept within a group) and the last block of each group is
/// padded. Returns how many blocks were appended (0 for an empty span).
template <int M>
std::size_t append_blocks(TriangleBlockVector<M>& out, std::span<const PrecomputedTriangle> tris);

/// One aligned (64-byte) float array per term plus the projection axes and primitive ids,
/// for the non-defective triangles of a whole mesh (in primitive order), and the report.
struct TriangleSoA {
    AlignedVector<float> n_u, n_v, n_d;
    AlignedVector<float> b_nu, b_nv, b_d;
    AlignedVector<float> c_nu, c_nv, c_d;
    AlignedVector<std::uint32_t> k, prim;
    PrecomputeReport report;

    std::size_t size() const { return prim.size(); }
    /// Entry i as a PrecomputedTriangle.
    PrecomputedTriangle at(std::size_t i) const {
        return {n_u[i],  n_v[i],  n_d[i], b_nu[i], b_nv[i], b_d[i],
                c_nu[i], c_nv[i], c_d[i], k[i],    prim[i]};
    }
    /// Precomputes `mesh` (errors as precompute_mesh).
    static TriangleSoA build(const MeshView& mesh);
};

extern template std::size_t append_blocks<4>(TriangleBlockVector<4>&,
                                             std::span<const PrecomputedTriangle>);
extern template std::size_t append_blocks<8>(TriangleBlockVector<8>&,
                                             std::span<const PrecomputedTriangle>);
extern template std::size_t append_blocks<16>(TriangleBlockVector<16>&,
                                              std::span<const PrecomputedTriangle>);

} // namespace kdpack
