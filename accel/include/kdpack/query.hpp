// What a Scene query is told besides its rays, and what it can report besides its hits: one
// small context argument for every query form (single rays, packets, packet groups, streams),
// in the spirit of Embree's RTCIntersectContext. The default context traces at full speed and
// counts nothing. Semantics of every field: docs/api.md, "Query context".
#pragma once

#include <cstdint>

namespace kdpack {

/// Rays a coherent group or stream query traces as one: consecutive packets of a group walk
/// the tree together, kGroupRays rays at a time (e.g. 4 packets of 16, an 8 x 8 pixel block of
/// a tile in Morton order), when their directions share one octant (docs/traversal.md,
/// "Group traversal").
inline constexpr int kGroupRays = 64;

/// Work counters of the kd-tree traversal, added to by every query whose context points at
/// them. A sign-mixed packet is traced as one register packet per direction octant and a
/// memory packet wider than the ISA as several register packets; each of those is one
/// `packet`, and a coherent group of them is one as well. A single ray is a packet of one.
struct TraversalStats {
    std::uint64_t rays = 0;                ///< rays (active lanes) given to the traversal
    std::uint64_t packets = 0;             ///< traversals that entered the scene box
    std::uint64_t inner_steps = 0;         ///< inner nodes visited (one SIMD step per packet)
    std::uint64_t leaves = 0;              ///< leaves visited (empty ones included)
    std::uint64_t triangle_tests = 0;      ///< packet x triangle tests (one SIMD test each)
    std::uint64_t lane_triangle_tests = 0; ///< active lanes summed over those tests
    /// Leaf triangles a group's frustum ruled out before any packet test (groups of rays with
    /// one common origin; docs/traversal.md, "Frustum culling")
    std::uint64_t culled_triangles = 0;
    std::uint64_t active_lane_steps = 0; ///< active lanes summed over inner steps and leaves

    /// Mean active lanes per visited node (inner or leaf); 0 when nothing was visited.
    double average_active_lanes() const {
        const std::uint64_t visits = inner_steps + leaves;
        return visits == 0 ? 0.0 : static_cast<double>(active_lane_steps) / visits;
    }
    /// The one place counters are summed.
    TraversalStats& operator+=(const TraversalStats& o) {
        rays += o.rays;
        packets += o.packets;
        inner_steps += o.inner_steps;
        leaves += o.leaves;
        triangle_tests += o.triangle_tests;
        lane_triangle_tests += o.lane_triangle_tests;
        culled_triangles += o.culled_triangles;
        active_lane_steps += o.active_lane_steps;
        return *this;
    }
    friend bool operator==(const TraversalStats&, const TraversalStats&) = default;
};

/// How the packets of a group query and the sorted packets of a stream are traced.
enum class Coherence : std::uint8_t {
    /// Runs of kGroupRays rays whose directions share one octant walk the tree as one group
    /// (camera tiles, shadow rays to or from one point): a node is loaded and decided once
    /// for all of them.
    coherent,
    /// Register packet by register packet: for rays that share few nodes (diffuse bounces),
    /// where a group would walk the union of their paths.
    incoherent,
};

/// The options and outputs of one query call. Every field has a default that traces at full
/// speed; a context is cheap to build and may be reused and shared between threads (the
/// stats sink is the caller's to synchronise: give each thread its own).
struct QueryContext {
    /// When set, the query adds its work to *stats (the counting instantiation of the
    /// traversal is chosen at run time: no rebuild needed); when null, nothing is counted.
    TraversalStats* stats = nullptr;
    /// The traversal of group and stream queries (single rays and single packets ignore it).
    Coherence coherence = Coherence::coherent;
};

} // namespace kdpack
