// Wald's packet kd-tree traversal, written once over the xsimd arch tag.
//
// I. Wald, "Realtime Ray Tracing and Interactive Global Illumination" (PhD thesis, 2004),
// ch. 7.2: a packet of W rays whose directions share their sign on every axis walks the tree
// as one. Each lane carries its own [tnear, tfar] (first from the scene box); an inner node
// costs one SIMD distance-to-split d = (split - O) / D, and the packet goes to the near child
// only, the far child only, or both (far pushed on a fixed-size stack of {node, tnear[W],
// tfar[W]}), depending on which of its active lanes need which side. Because the signs are
// shared, "near" is the same child for every lane. Leaves are intersected with the SIMD
// packet x block kernel (kdpack/simd/triangle_kernels.hpp).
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
// [d - s, tfar], with the same finite 1/D for D = 0, so a lane visits the cells the
// single-ray traversal visits for its ray.
//
// Leaves run the projection test (intersect_block) on KdTree::blocks() or, in the
// watertight mode, the watertight test (intersect_watertight_block) on
// KdTree::watertight_blocks(): the Block type parameter, chosen once per register packet
// (traverse_kd_tree).
//
// Include only from a translation unit compiled with the arch's flags (accel/src/isa/).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>

#include "kdpack/kd_build.hpp"
#include "kdpack/kd_node.hpp"
#include "kdpack/kd_tree.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/simd/packet.hpp"
#include "kdpack/simd/shims.hpp"
#include "kdpack/simd/slab_kernels.hpp"
#include "kdpack/simd/triangle_kernels.hpp"
#include "kdpack/simd/triangle_watertight_kernels.hpp"

namespace kdpack::simd {

/// Lanes of x whose sign bit is set (-0 included, so zero direction components sort by sign
/// like the IEEE infinities 1/+-0 they produce).
template <class Arch>
[[gnu::always_inline]] inline std::uint32_t sign_bits(const Floats<Arch>& x) {
    const Ints<Arch> bits = xsimd::bitwise_cast<Ints<Arch>>(x);
    return to_bitmask<Arch>(xsimd::bool_cast(bits < Ints<Arch>(0)));
}

/// Counters of one traversal, kept in registers and added to PacketTraversalStats at the end.
struct PacketCounters {
    std::uint64_t inner_steps = 0, leaves = 0, triangle_tests = 0, lane_triangle_tests = 0,
                  active_lane_steps = 0;
};

/// Traces the active lanes of `rays` through the tree. Precondition: all active lanes have
/// direction sign bits equal to bits 0, 1, 2 of `octant` (x, y, z). Closest hit (AnyHit =
/// false): hits are updated where a closer hit is found and those lanes returned. AnyHit:
/// returns the occluded lanes (hits.t bounds the distance: pass HitPacket::none()).
/// `scale` is KdTree::coordinate_scale(). Count = true adds the work to `counters`.
template <bool AnyHit, bool Count, class Arch, class Block>
Mask<Arch> traverse_kd_packet(std::span<const KdNode> nodes, std::span<const Block> blocks,
                              const Box3& bounds, float scale, const RayPacket<Arch>& rays,
                              std::uint32_t octant, HitPacket<Arch>& hits,
                              PacketCounters& counters) {
    using F = Floats<Arch>;
    const F inf(kInfinity);
    F tnear, tfar;
    // The scene box grown by the widest split band of the active lanes (kd_traverse.cpp grows
    // it by the ray's own band; a wider box only adds empty space around the scene). Lanes
    // with a NaN/Inf origin are left out: intersect_box rejects them anyway.
    float largest_origin = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const F o = xsimd::abs(rays.org[a]);
        largest_origin = std::fmax(largest_origin,
                                   reduce_max(xsimd::select(rays.active & (o < inf), o, F(0.0f))));
    }
    const float box_pad = kSplitBand * (scale + largest_origin);
    // `alive`: lanes still searching; `active`: alive lanes whose ray crosses the current cell.
    Mask<Arch> alive = intersect_box(rays, rays.active, bounds.grown(box_pad), tnear, tfar);
    Mask<Arch> found(false);
    if (xsimd::none(alive)) return found;
    const F band =
        F(kSplitBand) *
        (F(scale) + xsimd::max(xsimd::abs(rays.org[0]),
                               xsimd::max(xsimd::abs(rays.org[1]), xsimd::abs(rays.org[2]))));
    // Per axis: the split distances' finite 1/D and the band in t (as kd_traverse.cpp).
    F split_inv[3], slack[3];
    for (int a = 0; a < 3; ++a) {
        const F inv = rays.inv_dir[a];
        split_inv[a] =
            xsimd::select(xsimd::abs(inv) < inf, inv,
                          xsimd::select(inv > F(0.0f), F(kParallelInverse), F(-kParallelInverse)));
        slack[a] = band * xsimd::abs(split_inv[a]);
    }
    constexpr bool kWatertight = std::is_same_v<Block, KdTree::WatertightBlock>;
    static_assert(kWatertight || std::is_same_v<Block, KdTree::Block>);
    // The watertight test's form of the rays, prepared once per traversal.
    [[maybe_unused]] const auto sheared = [&] {
        if constexpr (kWatertight)
            return prepare_watertight(rays);
        else
            return 0;
    }();

    struct Entry {
        F tnear, tfar, floor;
        std::uint32_t node;
    };
    // At most one entry per tree level is pushed (kKdMaxDepth bounds the depth).
    Entry stack[kKdMaxDepth + 1];
    int top = 0;

    Mask<Arch> active = alive;
    std::uint32_t index = 0;
    const auto count_visit = [&](std::uint64_t& what) {
        if constexpr (Count) {
            ++what;
            counters.active_lane_steps += std::popcount(to_bitmask(active));
        }
    };
    for (;;) {
        const KdNode node = nodes[index];
        if (!node.is_leaf()) {
            count_visit(counters.inner_steps);
            const int axis = node.axis();
            const F d = (F(node.split()) - rays.org[axis]) * split_inv[axis];
            const F near_end = d + slack[axis], far_start = d - slack[axis];
            const bool below_first = ((octant >> axis) & 1u) == 0;
            const std::uint32_t near = below_first ? node.below_child() : node.below_child() + 1;
            const std::uint32_t far = below_first ? node.below_child() + 1 : node.below_child();
            const bool to_near = xsimd::any(and_not(active, near_end < tnear));
            const bool to_far = xsimd::any(and_not(active, far_start > tfar));
            if (to_near && to_far) {
                // A NaN end (both d and the band overflow) keeps the whole range on both sides.
                const F far_tnear = xsimd::select(far_start > tnear, far_start, tnear);
                const F near_tfar = xsimd::select(near_end < tfar, near_end, tfar);
                const Mask<Arch> far_lanes = active & (far_tnear <= tfar);
                const F start = xsimd::select(far_lanes, far_tnear, inf);
                const F floor = top > 0 ? std_min(start, stack[top - 1].floor) : start;
                stack[top++] = {far_tnear, tfar, floor, far};
                tfar = near_tfar;
                active = active & (tnear <= tfar);
                index = near;
            } else {
                index = to_far ? far : near;
            }
            continue;
        }

        count_visit(counters.leaves);
        const std::uint32_t end = node.first_block() + node.block_count();
        for (std::uint32_t b = node.first_block(); b < end; ++b) {
            const Block& block = blocks[b];
            if constexpr (Count) {
                const int real = block.count();
                counters.triangle_tests += real;
                counters.lane_triangle_tests +=
                    static_cast<std::uint64_t>(real) * std::popcount(to_bitmask(active));
            }
            Mask<Arch> hit;
            if constexpr (kWatertight)
                hit = intersect_watertight_block<AnyHit>(sheared, active, block, hits);
            else
                hit = intersect_block<AnyHit>(rays, active, block, hits);
            found = found | hit;
            if constexpr (AnyHit) {
                alive = and_not(alive, hit);
                active = and_not(active, hit);
                if (xsimd::none(active)) break;
            }
        }
        if constexpr (!AnyHit) {
            // Finished: a hit no farther than every cell still on the stack.
            const F floor = top > 0 ? stack[top - 1].floor : inf;
            alive = and_not(alive, found & (hits.t <= floor));
        }
        if (xsimd::none(alive)) return found;

        do {
            if (top == 0) return found;
            --top;
            tnear = stack[top].tnear;
            tfar = stack[top].tfar;
            index = stack[top].node;
            active = alive & (tnear <= tfar) & (tnear <= hits.t);
        } while (xsimd::none(active));
    }
}

/// traverse_kd_packet from the root over the leaf blocks of the tree's mode: the watertight
/// blocks in the watertight mode, the projection blocks otherwise.
template <bool AnyHit, bool Count, class Arch>
Mask<Arch> traverse_kd_tree(const KdTree& tree, const RayPacket<Arch>& rays, std::uint32_t octant,
                            HitPacket<Arch>& hits, PacketCounters& counters) {
    if (tree.watertight())
        return traverse_kd_packet<AnyHit, Count>(tree.nodes(), tree.watertight_blocks(),
                                                 tree.clip_bounds(), tree.coordinate_scale(), rays,
                                                 octant, hits, counters);
    return traverse_kd_packet<AnyHit, Count>(tree.nodes(), tree.blocks(), tree.clip_bounds(),
                                             tree.coordinate_scale(), rays, octant, hits, counters);
}

/// Traces lanes `valid` of a W-wide memory packet with register packets of Arch's width:
/// each register packet is split into sign-coherent groups (one per direction octant
/// present) that are traversed one after the other. Closest hit: records hits the Embree way
/// and returns the lanes hit. AnyHit: returns the occluded lanes (the packets are not
/// written). Lanes with a zero direction are not traced (a defined miss); the box test
/// rejects NaN/Inf origins and directions and empty or NaN windows.
template <bool AnyHit, bool Count, class Arch, int W>
std::uint32_t trace_memory_packet(const KdTree& tree, kdpack::RayPacket<W>& rays,
                                  kdpack::HitPacket<W>* hits, std::uint32_t valid,
                                  PacketTraversalStats* stats) {
    constexpr int N = kWidthOf<Arch>;
    static_assert(W % N == 0, "the memory packet is a whole number of register packets");
    if (tree.blocks().empty()) return 0;
    std::uint32_t result = 0;
    for (int first = 0; first < W; first += N) {
        if (((valid >> first) & first_lanes(N)) == 0) continue;
        RayPacket<Arch> r = load_rays<Arch>(rays, valid, first);
        const Floats<Arch> zero(0.0f);
        narrow(r.active, (r.dir[0] != zero) | (r.dir[1] != zero) | (r.dir[2] != zero));
        const std::uint32_t lanes = to_bitmask(r.active);
        if constexpr (Count) stats->rays += std::popcount(lanes);
        if (lanes == 0) continue;
        HitPacket<Arch> h = HitPacket<Arch>::none();
        if constexpr (!AnyHit) h = load_hits<Arch>(rays, *hits, first);

        const std::uint32_t negative[3] = {sign_bits<Arch>(r.dir[0]), sign_bits<Arch>(r.dir[1]),
                                           sign_bits<Arch>(r.dir[2])};
        Mask<Arch> found(false);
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
            PacketCounters counters;
            found = found | traverse_kd_tree<AnyHit, Count>(tree, r, octant, h, counters);
            if constexpr (Count) {
                stats->packets += counters.inner_steps + counters.leaves > 0 ? 1 : 0;
                stats->inner_steps += counters.inner_steps;
                stats->leaves += counters.leaves;
                stats->triangle_tests += counters.triangle_tests;
                stats->lane_triangle_tests += counters.lane_triangle_tests;
                stats->active_lane_steps += counters.active_lane_steps;
            }
        }
        if constexpr (!AnyHit) store_hits(h, found, rays, *hits, first);
        result |= to_bitmask(found) << first;
    }
    return result;
}

} // namespace kdpack::simd
