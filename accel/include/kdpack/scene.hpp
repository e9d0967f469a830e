// kdpack::Scene: the public facade a renderer uses. Build once from one or several indexed
// triangle meshes (geometries, each with an Embree-style mask), then query it from any number of
// threads with single rays, 4/8/16-wide ray packets in Embree's memory layout (kdpack/packet.hpp),
// or streams of arbitrary rays.
//
// Single rays use the kd-tree's scalar traversal. Packets use Wald's packet kd-tree traversal
// (I. Wald, "Realtime Ray Tracing and Interactive Global Illumination", PhD thesis, 2004,
// ch. 7), compiled once per ISA and chosen when the scene is built. Streams sort rays by
// direction octant and origin into native-width packets and scatter the results back in
// input order. Every query takes a QueryContext (query.hpp): traversal counters, coherence.
// Algorithm and measurements: docs/traversal.md; API contract and error policy: docs/api.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>

#include "kdpack/box.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/kd_build.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/query.hpp"
#include "kdpack/ray.hpp"

namespace kdpack {

/// One triangle mesh of a Scene, Embree's triangle geometry: a hit on it reports its index in
/// the Scene's geometry list as geom_id and the triangle's index in `mesh` as prim_id.
struct SceneGeometry {
    MeshView mesh;
    /// Embree's geometry mask: a ray skips this geometry when (ray mask & mask) == 0. While
    /// every geometry of a Scene keeps the default, ray masks are not read at all (docs/api.md,
    /// "Geometries").
    std::uint32_t mask = 0xffffffffu;
};

/// How to build a Scene.
struct SceneOptions {
    /// kd-tree build parameters (kd_build.hpp).
    KdBuildOptions build;
    /// The ISA of the packet and stream traversal; nullopt = selected_isa() (the best this
    /// CPU/OS runs, or the one the environment variable KDPACK_ISA names). A forced ISA this
    /// machine cannot run makes the constructor throw kdpack::Error (unsupported_isa).
    std::optional<Isa> isa;
    /// false: triangles with a NaN/Inf vertex coordinate are skipped and counted in
    /// report().triangles.non_finite, and triangles with coordinates within a few times of
    /// FLT_MAX (whose precomputed terms overflow float) in report().triangles.out_of_range.
    /// true: either is an error (invalid_mesh) that names the triangle. Zero-area triangles
    /// can never be hit and are always skipped and counted (zero_area).
    bool strict = false;
    /// false: the fast projection test with precomputed terms (Wald 2004), which may let a ray
    /// through a shared edge or vertex of a closed mesh escape (docs/robustness.md). true: the
    /// watertight test (Woop, Benthin & Wald 2013) for every query form: no ray escapes
    /// between triangles that share an edge. Costs a second copy of the leaf triangles
    /// (report().bytes includes it) and trace time (docs/robustness.md, "Watertight mode").
    bool watertight = false;
};

namespace detail {
struct SceneState;
struct SceneAccess;
} // namespace detail

/// A triangle scene ready for ray queries. Immutable after construction; every query is
/// const, thread-safe, never allocates and never throws (except for the group and stream
/// calls' argument checks at entry). Rays with a NaN/Inf origin or direction, a zero
/// direction or an empty/NaN window miss. Copies share the built tree (it is immutable); a
/// moved-from Scene is the empty scene.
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
    /// Builds the scene of several meshes, geometry g of `geometries` getting geom_id g (hits
    /// report it and the triangle's index within geometries[g].mesh). One kd-tree is built
    /// over all their triangles (the meshes are copied into one for the duration of the
    /// build). An empty list is the empty scene of no geometry, and an empty mesh a geometry
    /// that is never hit. Throws as Scene(mesh), each mesh error naming its geometry.
    explicit Scene(std::span<const SceneGeometry> geometries, const SceneOptions& options = {});
    /// Scene(MeshView{positions, indices}, options).
    Scene(std::span<const float> positions, std::span<const std::uint32_t> indices,
          const SceneOptions& options = {})
        : Scene(MeshView{positions, indices}, options) {}
    /// The scene saved in `path` by save(), checked against the `mesh` and `options` it is
    /// meant for: it answers every query exactly as Scene(mesh, options) does, without the
    /// build. The file must have been saved from this very mesh (a 64-bit hash of its positions
    /// and indices) with the same watertight mode and the same tree-shaping build options
    /// (traversal_cost, intersection_cost, empty_bonus, max_references_per_triangle and the
    /// depth limit; threads and max_memory_bytes do not shape the tree); options.isa and
    /// options.strict act as in the constructor. The file is read into memory, its checksum
    /// and the consistency of its content are checked (docs/data_layout.md, "Saved trees").
    /// report() is the saved build's, except build_seconds = 0. Throws kdpack::Error: io when
    /// the file cannot be opened or read; invalid_file when it is truncated, corrupt, not a
    /// saved tree, of another format version or byte order, or inconsistent; stale_file when it
    /// was saved from another mesh or with other options (build the scene and save it again);
    /// out_of_memory when its arrays cannot be allocated; and the constructor's
    /// unsupported_isa, invalid_argument (options out of range) and invalid_mesh (options.strict
    /// and an untraceable triangle).
    static Scene load(const std::filesystem::path& path, const MeshView& mesh,
                      const SceneOptions& options = {});
    Scene(const Scene&) = default;
    Scene& operator=(const Scene&) = default;
    /// Leaves `other` the empty scene.
    Scene(Scene&& other) noexcept;
    Scene& operator=(Scene&& other) noexcept;
    ~Scene();

    /// Closest hit within [ray.tmin, ray.tmax]: on a hit sets `hit` (t, u, v, prim, geom, Ng)
    /// and ray.tmax = hit.t and returns true; on a miss leaves both unchanged and returns false.
    /// Geometries the ray's mask excludes are skipped (SceneGeometry::mask).
    bool intersect(Ray& ray, Hit& hit, const QueryContext& context = {}) const;
    /// Whether any triangle is hit within [ray.tmin, ray.tmax] (masks as intersect()).
    bool occluded(const Ray& ray, const QueryContext& context = {}) const;

    // The packet queries are compiled (explicitly instantiated) for W = 4, 8, 16.

    /// Closest hits of a W-wide packet (W = 4, 8, 16), Embree's rtcIntersectW: lane i is
    /// traced iff valid[i] != 0 (Embree passes -1). A hit writes its t into rays.tfar and
    /// Ng, u, v, prim_id, geom_id, inst_id = kInvalidPrim into `hits`; a miss and an inactive
    /// lane leave both untouched. A lane whose prim_id is already valid only takes hits
    /// strictly before its tfar (kdpack/packet.hpp); initialise prim_id with clear_hits().
    /// Packets may lie at any address (docs/api.md, "Packets").
    template <int W>
    void intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                   std::span<const int, std::size_t(W)> valid,
                   const QueryContext& context = {}) const;
    /// Occlusion of a W-wide packet, Embree's rtcOccludedW: an active lane hit within
    /// [tnear, tfar] gets tfar = -inf; other lanes are left untouched.
    template <int W>
    void occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                  const QueryContext& context = {}) const;

    /// Closest hits of a group of W-wide packets, e.g. a 16 x 16 pixel tile as 16 packets of
    /// 16 (the entry point for large coherent packets): lane i of rays[m] is traced iff
    /// valid[m * W + i] != 0. With Coherence::coherent (the default) every run of
    /// kGroupRays / W consecutive packets whose traced lanes share one direction octant walks
    /// the tree as one (a node is visited when any of its rays needs it); other runs, and
    /// every packet with Coherence::incoherent, are traced packet by packet. Each lane gets
    /// the hit of intersect() on its packet (the same t bit for bit; on an exact tie between
    /// triangles at that t, either one), and untouched lanes stay untouched. Throws
    /// kdpack::Error (invalid_argument) unless hits.size() == rays.size() and valid.size() ==
    /// W * rays.size().
    template <int W>
    void intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                   std::span<const int> valid, const QueryContext& context = {}) const;
    /// Occlusion of a group of W-wide packets (the group form of occluded() on a packet): an
    /// active lane hit within [tnear, tfar] gets tfar = -inf. Throws kdpack::Error
    /// (invalid_argument) unless valid.size() == W * rays.size().
    template <int W>
    void occluded(std::span<RayPacket<W>> rays, std::span<const int> valid,
                  const QueryContext& context = {}) const;

    /// Closest hit of every ray: hits[i] = the hit of rays[i] (t, u, v, prim, geom, Ng), or
    /// Hit{} (prim = geom = kInvalidPrim, t = +inf) on a miss. Rays are sorted by direction octant
    /// and origin into packets of the ISA's width (and groups of them, as the coherence says); the
    /// order of `rays` does not matter for the results. Throws kdpack::Error (invalid_argument) if
    /// the sizes differ.
    void intersect(std::span<const Ray> rays, std::span<Hit> hits,
                   const QueryContext& context = {}) const;
    /// occluded[i] = 1 if rays[i] is occluded, else 0. Throws kdpack::Error
    /// (invalid_argument) if the sizes differ.
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                  const QueryContext& context = {}) const;

    /// The ISA the packet and stream queries run.
    Isa isa() const;
    /// Whether queries use the watertight test (SceneOptions::watertight).
    bool watertight() const;
    /// Rays per packet of the stream queries: isa_width(isa()).
    int stream_width() const { return isa_width(isa()); }
    /// Statistics of the build (triangles kept and skipped, nodes, bytes, time).
    const KdBuildReport& report() const;
    /// Bounds of the scene's valid triangles (empty for an empty scene).
    Box3 bounds() const;

    /// Writes the scene's tree to `path` (created or replaced) for Scene::load: a versioned
    /// binary file with the mesh's hash, the tree-shaping build options, the watertight mode
    /// and a checksum (docs/data_layout.md, "Saved trees"). The same mesh and options give the
    /// same bytes on every machine, ISA and thread count. Throws kdpack::Error: io when the
    /// file cannot be written (nothing is left at `path` then); invalid_argument for the empty
    /// Scene() or a moved-from scene, which were built from no mesh, and for a scene of no or
    /// several geometries or a geometry mask (a saved tree holds one unmasked mesh).
    void save(const std::filesystem::path& path) const;

  private:
    friend struct detail::SceneAccess;
    /// Never null: the empty scene's state when empty or moved from.
    std::shared_ptr<const detail::SceneState> state_;
};

} // namespace kdpack
