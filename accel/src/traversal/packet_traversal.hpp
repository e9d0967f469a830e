// Wald's packet kd-tree traversal, written once over the xsimd arch tag.
//
// I. Wald, "Realtime Ray Tracing and Interactive Global Illumination" (PhD thesis, 2004),
// ch. 7.2: a packet of W rays whose directions share their sign on every axis walks the tree
// as one. Each lane carries its own [tnear, tfar] (first from the scene box); an inner node
// costs one SIMD distance-to-split d = (split - O) / D, and the packet goes to the near child
// only, the far child only, or both (far pushed on a fixed-size stack of {node, tnear[W],
// tfar[W]}), depending on which of its active lanes need which side. Because the signs are
// shared, "near" is the same child for every lane. Leaves are intersected with the SIMD
// packet x triangle kernel (simd/triangle_kernels.hpp), one referenced triangle at a time.
//
// Early termination. A lane is finished once its hit is no farther than the start of every
// cell still on the stack for it: every point before that has been searched. Each stack entry
// keeps the per-lane minimum of the non-empty tnear below and at it (`floor`), so the test is
// one compare per leaf; in ordinary front-to-back order it is Wald's "hit before the cell's
// exit", and it stays right for rays lying in a split plane, which visit both children over
// the same range (as in the single-ray traversal, kd_traverse.cpp). Finished lanes leave the
// active mask; the packet stops when none is left. Popped cells re-derive their active lanes
// as tnear <= min(tfar, closest hit).
//
// Split band: each lane's range is cut at d with the same overlap as in the single-ray
// traversal (kd_traverse.cpp; kSplitBand, kd_tree.hpp): near [tnear, d + s], far
// [d - s, tfar], s from the point where the lane meets the plane, added before the division
// by D as there (so D = 0 needs no special case), and a lane visits the cells the single-ray
// traversal visits for its ray.
//
// Groups: traverse_kd_packets walks G register packets of one octant as one (a node is
// visited when any lane of any packet needs it; every lane keeps its own range, stack entry
// and termination, so each lane's answer is the one its packet gets alone). G = 1 is the
// packet traversal; the group queries and the streams use G = kGroupRays / width (64 rays:
// an 8 x 8 pixel block of camera rays), which shares a step's node load, branches and stack
// walk among 64 rays (docs/traversal.md, "Group traversal"). A group whose lanes share one
// origin skips, in leaves where several of its packets have lanes, the triangles its frustum
// rules out for every ray (frustum_cull.hpp).
//
// Leaves run the projection test (intersect_triangle) on the referenced KdTree::triangles()
// or, in the watertight mode, the watertight test (intersect_watertight_triangle) on
// KdTree::watertight_triangles(): the Triangle type parameter, chosen once per register
// packet (traverse_kd_tree). A closest hit carries the tree's triangle index as its prim; the
// caller's prim_id, geom_id and Ng are written once per hit lane at the end (complete_hits).
// In a masked tree (KdTree::masked, the Masked parameter, chosen with the triangle type) a
// triangle is tested only on the lanes whose ray mask shares a bit with its geometry's mask;
// an unmasked tree's loop has no mask test at all.
//
// Include only from a translation unit compiled with the arch's flags (the per-ISA TUs generated
// from traversal_isa.cpp.in).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>

#include "kd_node.hpp"
#include "kd_tree.hpp"
#include "kdpack/kd_build.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/query.hpp"
#include "simd/packet.hpp"
#include "simd/shims.hpp"
#include "simd/slab_kernels.hpp"
#include "simd/triangle_kernels.hpp"
#include "simd/triangle_watertight_kernels.hpp"
#include "traversal/frustum_cull.hpp"

namespace kdpack::simd {

/// Lanes of x whose sign bit is set (-0 included, so zero direction components sort by sign
/// like the IEEE infinities 1/+-0 they produce).
template <class Arch>
[[gnu::always_inline]] inline std::uint32_t sign_bits(const Floats<Arch>& x) {
    const Ints<Arch> bits = xsimd::bitwise_cast<Ints<Arch>>(x);
    return to_bitmask<Arch>(xsimd::bool_cast(bits < Ints<Arch>(0)));
}

/// `x`, through an empty asm statement that the optimizer must execute exactly where it is
/// written: a value chosen by a branch whose one side returns kept_in_branch(...) stays a
/// branch (a volatile asm cannot be executed speculatively, so no conditional move).
[[gnu::always_inline]] inline std::uint32_t kept_in_branch(std::uint32_t x) {
    asm volatile("" : "+r"(x));
    return x;
}

/// The per-axis terms of a register packet's split band, as a position offset towards the
/// far side: sign(1/D) * kSplitBand * (max |O| + max |D| * |t|) = constant + per_t * |t|
/// (as kd_traverse.cpp).
template <class Arch>
struct SplitTerms {
    Floats<Arch> per_t[3], constant[3];
};

/// The largest |x[a]| of three batches, by compares: xsimd::max (maxps with an undefined
/// pass-through on AVX-512) trips GCC 12's -Wuninitialized false positive when inlined here.
/// The two differ only in lanes with a NaN, which the box test rejects.
template <class Arch>
[[gnu::always_inline]] inline Floats<Arch> largest_magnitude(const Floats<Arch> (&x)[3]) {
    Floats<Arch> largest = xsimd::abs(x[0]);
    for (int a = 1; a < 3; ++a) {
        const Floats<Arch> m = xsimd::abs(x[a]);
        largest = xsimd::select(m > largest, m, largest);
    }
    return largest;
}

template <class Arch>
[[gnu::always_inline]] inline SplitTerms<Arch> split_terms(const RayPacket<Arch>& rays) {
    using F = Floats<Arch>;
    const F origin = largest_magnitude<Arch>(rays.org), reach = largest_magnitude<Arch>(rays.dir);
    SplitTerms<Arch> terms;
    for (int a = 0; a < 3; ++a) {
        // copysign(kSplitBand, 1/D) as a sign-bit transfer (1/D = +-inf for D = +-0 keeps
        // its sign, as in the single-ray traversal).
        const F sign =
            xsimd::bitwise_or(F(kSplitBand), xsimd::bitwise_and(rays.inv_dir[a], F(-0.0f)));
        terms.per_t[a] = sign * reach;
        terms.constant[a] = sign * origin;
    }
    return terms;
}

/// The largest |origin| component over the active lanes with a finite origin (NaN/Inf
/// origins are rejected by the box test anyway). The values compared are never NaN, so a
/// compare does what std::fmax would, without its libm call (as in kd_traverse.cpp).
template <class Arch>
[[gnu::always_inline]] inline float largest_origin(const RayPacket<Arch>& rays) {
    using F = Floats<Arch>;
    const F inf(kInfinity);
    float largest = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const F o = xsimd::abs(rays.org[a]);
        const float m = reduce_max(xsimd::select(rays.active & (o < inf), o, F(0.0f)));
        largest = m > largest ? m : largest;
    }
    return largest;
}

/// Traces the active lanes of G register packets through the tree as one: a node is visited
/// when any lane of any of the packets needs it, and each lane keeps its own range, stack
/// entries and termination, exactly as if its packet were traced alone (so G = 1 is the
/// plain packet traversal; a larger G shares the node loads, branches and stack walk of one
/// step among G·width rays). Masked: triangle t is tested only on the lanes whose ray mask
/// shares a bit with masks[t]. Precondition: all active lanes have direction sign bits equal
/// to bits 0, 1, 2 of `octant` (x, y, z). Closest hit (AnyHit = false): hits[g] are updated
/// where a closer hit is found and found[g] gets those lanes. AnyHit: found[g] gets the
/// occluded lanes (hits[g].t bounds the distance: pass HitPacket::none()). `scale` is
/// KdTree::coordinate_scale(). Count = true adds the work to `counters` (a step of the G
/// packets counts once, its active lanes over all of them).
template <bool AnyHit, bool Count, int G, bool Masked, class Arch, class Triangle>
void traverse_kd_packets(std::span<const KdNode> nodes, std::span<const Triangle> triangles,
                         std::span<const std::uint32_t> references,
                         std::span<const std::uint32_t> masks, const Box3& bounds, float scale,
                         const RayPacket<Arch>* rays, std::uint32_t octant, HitPacket<Arch>* hits,
                         Mask<Arch>* found, TraversalStats& counters) {
    using F = Floats<Arch>;
    const F inf(kInfinity);
    // The scene box grown by the widest box band of the active lanes (kd_traverse.cpp grows
    // it by the ray's own band; a wider box only adds empty space around the scene).
    float widest_origin = 0.0f;
    for (int g = 0; g < G; ++g) {
        const float o = largest_origin(rays[g]);
        widest_origin = o > widest_origin ? o : widest_origin;
    }
    const Box3 box = bounds.grown(kSplitBand * (scale + widest_origin));
    // Per packet: the lanes' ranges and `reach`, the largest |t| of each range, which bounds
    // t_plane in the split band (updated with the range, as in kd_traverse.cpp).
    F tnear[G], tfar[G], reach[G];
    // Both by compares, for the reason given at largest_magnitude; they equal
    // kd_traverse.cpp's max_or(|t0|, |t1|) and min_or(|t|, reach), NaN rules included.
    const auto reach_of = [](const F& t0, const F& t1) {
        const F a = xsimd::abs(t0), b = xsimd::abs(t1);
        return xsimd::select(a > b, a, b);
    };
    // `alive`: lanes still searching; `active`: alive lanes whose ray crosses the current cell.
    Mask<Arch> alive[G], active[G];
    SplitTerms<Arch> terms[G];
    bool any_alive = false;
    for (int g = 0; g < G; ++g) {
        found[g] = no_lanes<Arch>();
        alive[g] = intersect_box(rays[g], rays[g].active, box, tnear[g], tfar[g]);
        reach[g] = reach_of(tnear[g], tfar[g]);
        active[g] = alive[g];
        any_alive = any_alive || xsimd::any(alive[g]);
        terms[g] = split_terms(rays[g]);
    }
    if (!any_alive) return;
    constexpr bool kWatertight = std::is_same_v<Triangle, WatertightTriangle>;
    static_assert(kWatertight || std::is_same_v<Triangle, KdTriangle>);
    // The watertight test's form of the rays, prepared once per traversal.
    struct NoSheared {};
    using Sheared = std::conditional_t<kWatertight, WatertightPacket<Arch>, NoSheared>;
    Sheared sheared[G];
    if constexpr (kWatertight)
        for (int g = 0; g < G; ++g)
            sheared[g] = prepare_watertight(rays[g]);

    // Groups with one common origin cull leaf triangles by their frustum (frustum_cull.hpp).
    // The watertight test is not the projection test the cull bounds, so it culls nothing.
    constexpr bool kCull = G > 1 && !kWatertight;
    struct NoFrustum {};
    std::conditional_t<kCull, GroupFrustum<Arch>, NoFrustum> frustum;
    if constexpr (kCull) frustum = group_frustum(rays, G);

    struct Entry {
        F tnear[G], tfar[G], floor[G];
        std::uint32_t node;
    };
    // At most one entry per tree level is pushed (kKdMaxDepth bounds the depth).
    Entry stack[kKdMaxDepth + 1];
    int top = 0;

    const auto count_visit = [&](std::uint64_t& what) {
        if constexpr (Count) {
            ++what;
            for (int g = 0; g < G; ++g)
                counters.active_lane_steps += std::popcount(to_bitmask(active[g]));
        }
    };

    // The steps of the walk, each inlined into the loop below (named, they cost nothing:
    // the same instructions as one loop body, callgrind).

    // Pushes the far child with each lane's far range and narrows the lanes to the near one.
    const auto push_far = [&](std::uint32_t far, const F(&near_end)[G], const F(&far_start)[G])
        __attribute__((always_inline)) {
        Entry& entry = stack[top];
        for (int g = 0; g < G; ++g) {
            // A NaN end (a parallel lane at the band's edge) keeps the whole range.
            const F far_tnear = xsimd::select(far_start[g] > tnear[g], far_start[g], tnear[g]);
            const F near_tfar = xsimd::select(near_end[g] < tfar[g], near_end[g], tfar[g]);
            const F start = xsimd::select(active[g] & (far_tnear <= tfar[g]), far_tnear, inf);
            entry.floor[g] = top > 0 ? std_min(start, stack[top - 1].floor[g]) : start;
            entry.tnear[g] = far_tnear;
            entry.tfar[g] = tfar[g];
            tfar[g] = near_tfar;
            reach[g] = reach_of(tnear[g], tfar[g]);
            active[g] = active[g] & (tnear[g] <= tfar[g]);
        }
        entry.node = far;
        ++top;
    };

    // An inner node: the child to visit next, the far one pushed when some lanes need both.
    const auto inner_step = [&](const KdNode& node) __attribute__((always_inline)) {
        count_visit(counters.inner_steps);
        const int axis = node.axis();
        const F split(node.split());
        // The lanes of all packets are or-ed first, so that a step takes one branch per side
        // whatever G is. The band and the ends are those of kd_traverse.cpp (NaN for a
        // parallel lane exactly at the band's edge, which push_far reads as "both").
        F near_end[G], far_start[G];
        Mask<Arch> near_lanes = no_lanes<Arch>(), far_lanes = no_lanes<Arch>();
        for (int g = 0; g < G; ++g) {
            const F inv = rays[g].inv_dir[axis];
            const F split_offset = split - rays[g].org[axis];
            const F t_plane = xsimd::abs(split_offset * inv);
            const F band =
                terms[g].constant[axis] +
                terms[g].per_t[axis] * xsimd::select(t_plane < reach[g], t_plane, reach[g]);
            near_end[g] = (split_offset + band) * inv;
            far_start[g] = (split_offset - band) * inv;
            near_lanes = near_lanes | and_not(active[g], near_end[g] < tnear[g]);
            far_lanes = far_lanes | and_not(active[g], far_start[g] > tfar[g]);
        }
        const bool to_near = xsimd::any(near_lanes), to_far = xsimd::any(far_lanes);
        const bool below_first = ((octant >> axis) & 1u) == 0;
        const std::uint32_t near = below_first ? node.below_child() : node.below_child() + 1;
        const std::uint32_t far = below_first ? node.below_child() + 1 : node.below_child();
        if (to_near && to_far) {
            push_far(far, near_end, far_start);
            return near;
        }
        // A branch, not a conditional move: the next node's load is then issued on the
        // predicted side at once instead of waiting for this step's float math (GCC 12
        // if-converts the plain ?: and the walk becomes one long dependency chain).
        return to_far ? kept_in_branch(far) : near;
    };

    // A leaf: every referenced triangle against every packet with active lanes, in storage
    // order (grouped by projection axis, so the projection's row choice is predictable).
    const auto visit_leaf = [&](const KdNode& node) __attribute__((always_inline)) {
        count_visit(counters.leaves);
        const std::uint32_t end = node.first_reference() + node.reference_count();
        // The cull costs about two packet tests: worth it only where it can save more, when
        // at least two packets have lanes in this cell.
        bool cull = false;
        if constexpr (kCull) {
            int packets = 0;
            for (int g = 0; g < G; ++g)
                packets += xsimd::any(active[g]) ? 1 : 0;
            cull = frustum.valid && packets >= 2;
        }
        for (std::uint32_t r = node.first_reference(); r < end; ++r) {
            const std::uint32_t index = references[r];
            const Triangle& triangle = triangles[index];
            if constexpr (kCull)
                if (cull && frustum_misses(frustum, triangle.terms)) {
                    if constexpr (Count) ++counters.culled_triangles;
                    continue;
                }
            bool any_active = false;
            for (int g = 0; g < G; ++g) {
                Mask<Arch> lanes = active[g];
                if constexpr (Masked)
                    lanes = lanes &
                            xsimd::bool_cast((rays[g].mask & Ints<Arch>(static_cast<std::int32_t>(
                                                                 masks[index]))) != Ints<Arch>(0));
                if (xsimd::none(lanes)) {
                    if constexpr (AnyHit && Masked)
                        any_active = any_active || xsimd::any(active[g]);
                    continue;
                }
                if constexpr (Count) {
                    ++counters.triangle_tests;
                    counters.lane_triangle_tests += std::popcount(to_bitmask(lanes));
                }
                Mask<Arch> hit;
                if constexpr (kWatertight)
                    hit = intersect_watertight_triangle<AnyHit>(sheared[g], lanes, triangle,
                                                                hits[g], index);
                else
                    hit =
                        intersect_triangle<AnyHit>(rays[g], lanes, triangle.terms, hits[g], index);
                found[g] = found[g] | hit;
                if constexpr (AnyHit) {
                    alive[g] = and_not(alive[g], hit);
                    active[g] = and_not(active[g], hit);
                    any_active = any_active || xsimd::any(active[g]);
                }
            }
            if constexpr (AnyHit)
                if (!any_active) break;
        }
    };

    // After a leaf: retires the finished lanes and pops the next cell some lane still needs
    // into `index`; false when the walk is over.
    const auto next_cell = [&](std::uint32_t & index) __attribute__((always_inline)) {
        Mask<Arch> alive_lanes = no_lanes<Arch>();
        for (int g = 0; g < G; ++g) {
            if constexpr (!AnyHit) {
                // Finished: a hit no farther than every cell still on the stack.
                const F floor = top > 0 ? stack[top - 1].floor[g] : inf;
                alive[g] = and_not(alive[g], found[g] & (hits[g].t <= floor));
            }
            alive_lanes = alive_lanes | alive[g];
        }
        if (xsimd::none(alive_lanes)) return false;
        Mask<Arch> active_lanes = no_lanes<Arch>();
        do {
            if (top == 0) return false;
            --top;
            for (int g = 0; g < G; ++g) {
                tnear[g] = stack[top].tnear[g];
                tfar[g] = stack[top].tfar[g];
                reach[g] = reach_of(tnear[g], tfar[g]);
                active[g] = alive[g] & (tnear[g] <= tfar[g]) & (tnear[g] <= hits[g].t);
                active_lanes = active_lanes | active[g];
            }
            index = stack[top].node;
        } while (xsimd::none(active_lanes));
        return true;
    };

    std::uint32_t index = 0;
    for (;;) {
        const KdNode node = nodes[index];
        if (!node.is_leaf()) {
            index = inner_step(node);
            continue;
        }
        visit_leaf(node);
        if (!next_cell(index)) return;
    }
}

/// traverse_kd_packets from the root over the triangles of the tree's mode: their vertices
/// in the watertight mode, their precomputed terms otherwise.
template <bool AnyHit, bool Count, int G, bool Masked, class Arch>
void traverse_tree_triangles(const KdTree& tree, const RayPacket<Arch>* rays, std::uint32_t octant,
                             HitPacket<Arch>* hits, Mask<Arch>* found, TraversalStats& counters) {
    if (tree.watertight())
        traverse_kd_packets<AnyHit, Count, G, Masked>(
            tree.nodes(), tree.watertight_triangles(), tree.references(), tree.triangle_masks(),
            tree.clip_bounds(), tree.coordinate_scale(), rays, octant, hits, found, counters);
    else
        traverse_kd_packets<AnyHit, Count, G, Masked>(
            tree.nodes(), tree.triangles(), tree.references(), tree.triangle_masks(),
            tree.clip_bounds(), tree.coordinate_scale(), rays, octant, hits, found, counters);
}

/// traverse_tree_triangles, masked iff the tree is (KdTree::masked).
template <bool AnyHit, bool Count, int G, class Arch>
void traverse_kd_tree(const KdTree& tree, const RayPacket<Arch>* rays, std::uint32_t octant,
                      HitPacket<Arch>* hits, Mask<Arch>* found, TraversalStats& counters) {
    if (tree.masked())
        traverse_tree_triangles<AnyHit, Count, G, true>(tree, rays, octant, hits, found, counters);
    else
        traverse_tree_triangles<AnyHit, Count, G, false>(tree, rays, octant, hits, found, counters);
}

/// Turns the tree triangle index in prim_id of the hit lanes `lanes` of a memory packet into
/// the caller's prim_id, geom_id and Ng (KdTree::identify): once per final hit, off the loop.
template <int W>
void complete_hits(const KdTree& tree, kdpack::HitPacket<W>& hits, std::uint32_t lanes) {
    for (; lanes != 0; lanes &= lanes - 1) {
        const int i = std::countr_zero(lanes);
        const KdTree::Identity id = tree.identify(hits.prim_id[i]);
        hits.prim_id[i] = id.prim;
        hits.geom_id[i] = id.geom;
        hits.Ng_x[i] = id.Ng.x;
        hits.Ng_y[i] = id.Ng.y;
        hits.Ng_z[i] = id.Ng.z;
    }
}

/// Adds one traversal's counters to `stats` (a traversal that visited a node is a packet).
inline void add_counters(TraversalStats counters, TraversalStats& stats) {
    counters.packets = counters.inner_steps + counters.leaves > 0 ? 1 : 0;
    stats += counters;
}

/// The active lanes of a register packet whose direction is not zero (a zero direction is a
/// defined miss and is not traced).
template <class Arch>
[[gnu::always_inline]] inline void drop_zero_directions(RayPacket<Arch>& r) {
    const Floats<Arch> zero(0.0f);
    narrow(r.active, (r.dir[0] != zero) | (r.dir[1] != zero) | (r.dir[2] != zero));
}

/// Traces the active lanes of one register packet, split into sign-coherent groups (one per
/// direction octant present) traversed one after the other. Returns the lanes hit (closest
/// hit, `h` updated) or occluded (AnyHit).
template <bool AnyHit, bool Count, class Arch>
Mask<Arch> trace_register_packet(const KdTree& tree, RayPacket<Arch>& r, HitPacket<Arch>& h,
                                 TraversalStats* stats) {
    const std::uint32_t lanes = to_bitmask(r.active);
    const std::uint32_t negative[3] = {sign_bits<Arch>(r.dir[0]), sign_bits<Arch>(r.dir[1]),
                                       sign_bits<Arch>(r.dir[2])};
    Mask<Arch> found = no_lanes<Arch>();
    for (std::uint32_t remaining = lanes; remaining != 0;) {
        // The octant of the lowest remaining lane, and every lane that shares it.
        const int lane = std::countr_zero(remaining);
        std::uint32_t octant = 0, group = remaining;
        for (int a = 0; a < 3; ++a) {
            const bool neg = (negative[a] >> lane) & 1u;
            octant |= std::uint32_t{neg} << a;
            group &= neg ? negative[a] : ~negative[a];
        }
        remaining &= ~group;
        r.active = from_bitmask<Arch>(group);
        TraversalStats counters;
        Mask<Arch> group_found;
        traverse_kd_tree<AnyHit, Count, 1>(tree, &r, octant, &h, &group_found, counters);
        found = found | group_found;
        if constexpr (Count) add_counters(counters, *stats);
    }
    return found;
}

/// Traces lanes `valid` of a W-wide memory packet with register packets of Arch's width
/// (trace_register_packet on each). Closest hit: records hits the Embree way and returns the
/// lanes hit. AnyHit: returns the occluded lanes (the packets are not written). Lanes with a
/// zero direction are not traced (a defined miss); the box test rejects NaN/Inf origins and
/// directions and empty or NaN windows.
template <bool AnyHit, bool Count, class Arch, int W>
std::uint32_t trace_memory_packet(const KdTree& tree, kdpack::RayPacket<W>& rays,
                                  kdpack::HitPacket<W>* hits, std::uint32_t valid,
                                  TraversalStats* stats) {
    constexpr int N = kWidthOf<Arch>;
    static_assert(W % N == 0, "the memory packet is a whole number of register packets");
    if (tree.triangles().empty()) return 0;
    std::uint32_t result = 0;
    for (int first = 0; first < W; first += N) {
        if (((valid >> first) & first_lanes(N)) == 0) continue;
        RayPacket<Arch> r = load_rays<Arch>(rays, valid, first);
        drop_zero_directions(r);
        const std::uint32_t lanes = to_bitmask(r.active);
        if constexpr (Count) stats->rays += std::popcount(lanes);
        if (lanes == 0) continue;
        HitPacket<Arch> h = HitPacket<Arch>::none();
        if constexpr (!AnyHit) h = load_hits<Arch>(rays, *hits, first);
        const Mask<Arch> found = trace_register_packet<AnyHit, Count>(tree, r, h, stats);
        if constexpr (!AnyHit) store_hits(h, found, rays, *hits, first);
        result |= to_bitmask(found) << first;
    }
    if constexpr (!AnyHit) complete_hits(tree, *hits, result);
    return result;
}

/// Traces `count` W-wide memory packets (count * W <= kGroupRays), lanes valid[m] of rays[m],
/// as one group of register packets when all their traced lanes share one direction octant
/// (traverse_kd_packets with G = kGroupRays / width: camera rays of an 8 x 8 pixel block),
/// and register packet by register packet otherwise (trace_register_packet). result[m] gets
/// the lanes of packet m hit (closest hit, written the Embree way into rays[m], hits[m]) or
/// occluded (AnyHit: hits is null and the packets are not written). Lanes as in
/// trace_memory_packet.
template <bool AnyHit, bool Count, class Arch, int W>
void trace_memory_group(const KdTree& tree, kdpack::RayPacket<W>* rays, kdpack::HitPacket<W>* hits,
                        const std::uint32_t* valid, int count, std::uint32_t* result,
                        TraversalStats* stats) {
    constexpr int N = kWidthOf<Arch>;
    constexpr int R = W / N;
    constexpr int G = kGroupRays / N;
    static_assert(W % N == 0 && kGroupRays % W == 0);
    for (int m = 0; m < count; ++m)
        result[m] = 0;
    if (tree.triangles().empty()) return;
    RayPacket<Arch> r[G];
    HitPacket<Arch> h[G];
    Mask<Arch> found[G];
    // Per axis: every traced lane's direction negative / non-negative so far.
    bool all_negative[3] = {true, true, true}, all_positive[3] = {true, true, true};
    bool any_lane = false;
    const int used = count * R;
    for (int i = 0; i < used; ++i) {
        const int m = i / R, first = (i % R) * N;
        r[i] = load_rays<Arch>(rays[m], valid[m], first);
        drop_zero_directions(r[i]);
        const std::uint32_t lanes = to_bitmask(r[i].active);
        if constexpr (Count) stats->rays += std::popcount(lanes);
        any_lane = any_lane || lanes != 0;
        h[i] = HitPacket<Arch>::none();
        if constexpr (!AnyHit) h[i] = load_hits<Arch>(rays[m], hits[m], first);
        for (int a = 0; a < 3; ++a) {
            const std::uint32_t negative = sign_bits<Arch>(r[i].dir[a]) & lanes;
            all_negative[a] = all_negative[a] && negative == lanes;
            all_positive[a] = all_positive[a] && negative == 0;
        }
    }
    if (!any_lane) return;
    bool coherent = true;
    std::uint32_t octant = 0;
    for (int a = 0; a < 3; ++a) {
        coherent = coherent && (all_negative[a] || all_positive[a]);
        octant |= std::uint32_t{all_negative[a]} << a;
    }
    if (coherent) {
        // The unused register packets of a short group copy a used one, with no active lane.
        for (int i = used; i < G; ++i) {
            r[i] = r[0];
            r[i].active = no_lanes<Arch>();
            h[i] = h[0];
        }
        TraversalStats counters;
        traverse_kd_tree<AnyHit, Count, G>(tree, r, octant, h, found, counters);
        if constexpr (Count) add_counters(counters, *stats);
    } else {
        for (int i = 0; i < used; ++i)
            found[i] = xsimd::any(r[i].active)
                           ? trace_register_packet<AnyHit, Count>(tree, r[i], h[i], stats)
                           : no_lanes<Arch>();
    }
    for (int i = 0; i < used; ++i) {
        const int m = i / R, first = (i % R) * N;
        if constexpr (!AnyHit) store_hits(h[i], found[i], rays[m], hits[m], first);
        result[m] |= to_bitmask(found[i]) << first;
    }
    if constexpr (!AnyHit)
        for (int m = 0; m < count; ++m)
            complete_hits(tree, hits[m], result[m]);
}

} // namespace kdpack::simd
