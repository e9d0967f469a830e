// kdpack::Scene: the public facade a renderer uses. Build once from an indexed triangle mesh,
// then query it from any number of threads with single rays, 4/8/16-wide ray packets in
// Embree's memory layout (kdpack/packet.hpp), or streams of arbitrary rays.
//
// Single rays use the kd-tree's scalar traversal (kd_tree.hpp). Packets use Wald's packet
// kd-tree traversal (I. Wald, "Realtime Ray Tracing and Interactive Global Illumination",
// PhD thesis, 2004, ch. 7), compiled once per ISA (kd_packet_traversal.hpp) and chosen when
// the scene is built. Streams bin rays by direction octant into native-width packets and
// scatter the results back in input order. Algorithm and measurements: docs/traversal.md;
// API contract and error policy: docs/api.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "kdpack/box.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/kd_build.hpp"
#include "kdpack/kd_tree.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"

namespace kdpack {

/// How to build a Scene.
struct SceneOptions {
    /// kd-tree build parameters (kd_build.hpp).
    KdBuildOptions build;
    /// The ISA of the packet and stream traversal; nullopt = selected_isa() (the best this
    /// CPU/OS runs, or the one the environment variable KDPACK_ISA names). A forced ISA this
    /// machine cannot run makes the constructor throw kdpack::Error (unsupported_isa).
    std::optional<Isa> isa;
    /// false: triangles with a NaN/Inf vertex coordinate are skipped and counted in
    /// report().triangles.non_finite. true: such a triangle is an error (invalid_mesh).
    /// Zero-area triangles can never be hit and are always skipped and counted (zero_area).
    bool strict = false;
    /// false: the fast projection test with precomputed terms (Wald 2004), which may let a ray
    /// through a shared edge or vertex of a closed mesh escape (docs/robustness.md). true: the
    /// watertight test (Woop, Benthin & Wald 2013) for every query form: no ray escapes
    /// between triangles that share an edge. Costs a second copy of the leaf triangles
    /// (report().bytes includes it) and trace time (docs/robustness.md, "Watertight mode").
    bool watertight = false;
};

/// Work counters of packet traversal, summed over the calls that take them. They count only
/// in a build with the CMake option KDPACK_STATS=ON (KdTree::kStatsEnabled); otherwise the
/// counting overloads leave them untouched. A sign-mixed packet is traced as one register
/// packet per direction octant, and a memory packet wider than the ISA as several register
/// packets: each of those is one `packet`.
struct PacketTraversalStats {
    std::uint64_t rays = 0;                ///< active lanes given to the traversal
    std::uint64_t packets = 0;             ///< register packets that entered the scene box
    std::uint64_t inner_steps = 0;         ///< inner nodes visited (one SIMD step per packet)
    std::uint64_t leaves = 0;              ///< leaves visited (empty ones included)
    std::uint64_t triangle_tests = 0;      ///< packet x triangle tests (one SIMD test each)
    std::uint64_t lane_triangle_tests = 0; ///< active lanes summed over those tests
    std::uint64_t active_lane_steps = 0;   ///< active lanes summed over inner steps and leaves

    /// Mean active lanes per visited node (inner or leaf); 0 when nothing was visited.
    double average_active_lanes() const {
        const std::uint64_t visits = inner_steps + leaves;
        return visits == 0 ? 0.0 : static_cast<double>(active_lane_steps) / visits;
    }
    PacketTraversalStats& operator+=(const PacketTraversalStats& o) {
        rays += o.rays;
        packets += o.packets;
        inner_steps += o.inner_steps;
        leaves += o.leaves;
        triangle_tests += o.triangle_tests;
        lane_triangle_tests += o.lane_triangle_tests;
        active_lane_steps += o.active_lane_steps;
        return *this;
    }
};

namespace detail {
template <int W>
struct PacketTracer;
} // namespace detail

/// A triangle scene ready for ray queries. Immutable after construction; every query is
/// const, thread-safe, never allocates and never throws (except for the stream calls'
/// argument check at entry). Rays with a NaN/Inf origin or direction, a zero direction or an
/// empty/NaN window miss.
/// Rays a group query traces as one: consecutive packets of a group are traversed together,
/// kGroupRays rays at a time (e.g. 4 packets of 16, an 8 x 8 pixel block of a tile in Morton
/// order), when their directions share one octant (docs/traversal.md, "Group traversal").
inline constexpr int kGroupRays = 64;

class Scene {
  public:
    /// An empty scene: every ray misses. Its isa() is Isa::scalar.
    Scene();
    /// Builds the scene of `mesh`. The mesh is only read during the call: the scene keeps its
    /// own precomputed triangles (no positions or indices), so the caller's buffers may be
    /// freed afterwards. An empty mesh is legal (every ray misses). Throws kdpack::Error:
    /// invalid_mesh for an index out of range, a buffer length not a multiple of 3, or (with
    /// options.strict) a triangle with a non-finite vertex; invalid_argument for build
    /// options out of range; unsupported_isa for a forced ISA this machine cannot run or a
    /// bad KDPACK_ISA.
    explicit Scene(const MeshView& mesh, const SceneOptions& options = {});
    /// Scene(MeshView{positions, indices}, options).
    Scene(std::span<const float> positions, std::span<const std::uint32_t> indices,
          const SceneOptions& options = {})
        : Scene(MeshView{positions, indices}, options) {}

    /// Closest hit within [ray.tmin, ray.tmax]: on a hit sets `hit` and ray.tmax = hit.t and
    /// returns true; on a miss leaves both unchanged and returns false.
    bool intersect(Ray& ray, Hit& hit) const;
    /// Whether any triangle is hit within [ray.tmin, ray.tmax].
    bool occluded(const Ray& ray) const;

    // The packet queries are compiled (explicitly instantiated) for W = 4, 8, 16.

    /// Closest hits of a W-wide packet (W = 4, 8, 16), Embree's rtcIntersectW: lane i is
    /// traced iff valid[i] != 0 (Embree passes -1). A hit writes its t into rays.tfar and
    /// u, v, prim_id, geom_id = 0, inst_id = kInvalidPrim into `hits`; a miss and an inactive
    /// lane leave both untouched. A lane whose prim_id is already valid only takes hits
    /// strictly before its tfar (kdpack/packet.hpp); initialise prim_id with clear_hits().
    template <int W>
    void intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                   std::span<const int, std::size_t(W)> valid) const;
    /// Occlusion of a W-wide packet, Embree's rtcOccludedW: an active lane hit within
    /// [tnear, tfar] gets tfar = -inf; other lanes are left untouched.
    template <int W>
    void occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid) const;
    /// intersect() that also adds its work to `stats` (see PacketTraversalStats).
    template <int W>
    void intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                   std::span<const int, std::size_t(W)> valid, PacketTraversalStats& stats) const;
    /// occluded() that also adds its work to `stats`.
    template <int W>
    void occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                  PacketTraversalStats& stats) const;

    /// Closest hits of a group of W-wide packets, e.g. a 16 x 16 pixel tile as 16 packets of
    /// 16 (the entry point for large coherent packets): lane i of rays[m] is traced iff
    /// valid[m * W + i] != 0. Every run of kGroupRays / W consecutive packets whose traced
    /// lanes share one direction octant walks the tree as one (a node is visited when any of
    /// its rays needs it); other runs are traced packet by packet. Each lane gets the hit of
    /// intersect() on its packet (the same t bit for bit; on an exact tie between triangles
    /// at that t, either one), and untouched lanes stay untouched. Throws kdpack::Error
    /// (invalid_argument) unless hits.size() == rays.size() and valid.size() == W *
    /// rays.size().
    template <int W>
    void intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                   std::span<const int> valid) const;
    /// Occlusion of a group of W-wide packets traced together (the group form of
    /// occluded(RayPacket<W>&, ...)): an active lane hit within [tnear, tfar] gets
    /// tfar = -inf. Throws kdpack::Error (invalid_argument) unless
    /// valid.size() == W * rays.size().
    template <int W>
    void occluded(std::span<RayPacket<W>> rays, std::span<const int> valid) const;
    /// The group intersect() that also adds its work to `stats`.
    template <int W>
    void intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                   std::span<const int> valid, PacketTraversalStats& stats) const;
    /// The group occluded() that also adds its work to `stats`.
    template <int W>
    void occluded(std::span<RayPacket<W>> rays, std::span<const int> valid,
                  PacketTraversalStats& stats) const;

    /// Closest hit of every ray: hits[i] = the hit of rays[i] (t, u, v, prim), or Hit{}
    /// (prim = kInvalidPrim, t = +inf) on a miss. Rays are grouped by direction octant into
    /// packets of the ISA's width; the order of `rays` does not matter for the results.
    /// Throws kdpack::Error (invalid_argument) if the sizes differ.
    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const;
    /// occluded[i] = 1 if rays[i] is occluded, else 0. Throws kdpack::Error
    /// (invalid_argument) if the sizes differ.
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const;

    /// The ISA the packet and stream queries run.
    Isa isa() const { return isa_; }
    /// Whether queries use the watertight test (SceneOptions::watertight).
    bool watertight() const { return tree_.watertight(); }
    /// Rays per packet of the stream queries: isa_width(isa()).
    int stream_width() const { return isa_width(isa_); }
    /// Statistics of the build (triangles kept and skipped, nodes, bytes, time).
    const KdBuildReport& report() const { return tree_.report(); }
    /// Bounds of the scene's valid triangles (empty for an empty scene).
    Box3 bounds() const { return tree_.bounds(); }
    /// The kd-tree (for tools: per-ray statistics, node and block counts).
    const KdTree& tree() const { return tree_; }

  private:
    template <int W>
    const detail::PacketTracer<W>& tracer() const;

    KdTree tree_;
    Isa isa_ = Isa::scalar;
    const detail::PacketTracer<4>* tracer4_;
    const detail::PacketTracer<8>* tracer8_;
    const detail::PacketTracer<16>* tracer16_;
};

} // namespace kdpack
