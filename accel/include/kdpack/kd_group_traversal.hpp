// Large coherent packets: a group of up to kGroupRays rays (G register packets of the arch's
// width N, e.g. a 16x16 pixel tile as 16 AVX-512 packets) walks the kd-tree as one, with
// interval arithmetic at inner nodes (Reshetov, Soupikov, Hurley, "Multi-Level Ray Tracing
// Algorithm", SIGGRAPH 2005) and a per-packet cell test at leaves.
//
// Each register packet is summarised by the per-axis bounds of its lanes' origins and
// reciprocal directions and by one conservative [tnear, tfar] (smallest entry, largest exit
// of its lanes in the scene box). The summaries sit lane by lane in batches over the packets
// (lane g = packet g), so an inner node costs ~20 SIMD operations for the whole group. The
// interval [dlo, dhi] of every lane's float distance to the split plane, fl(fl(split - O) *
// (1/D)), follows from the bounds because rounding is monotone; it is widened by m, a bound
// of 16 times the traversal's split band (kSplitBand, kd_tree.hpp) over the packet's lanes. A
// packet needs the near child unless dhi < tnear and the far child unless dlo > tfar, so the
// group visits, for every lane, a superset of the cells traverse_kd_packet visits for it, in
// the same front-to-back order (the lanes traced together share their direction octant). At
// a leaf each packet whose interval reaches it tests the lanes whose ray meets the leaf's
// cell grown by the same margin, before their closest hit; a lane is finished once it has a
// hit no farther than its packet's smallest entry into the cells still on the stack. A
// reciprocal-direction bound that is infinite (a zero direction component in some lane) makes
// the packet's interval unbounded on that axis: both children.
//
// Measured (docs/performance-log.md, "Coherent rays"): slower than traverse_kd_packet per
// packet: the per-packet [tnear, tfar] and the product of origin and 1/D bounds decouple the
// lanes, so the group visits many cells no lane enters.
//
// Include only from a translation unit compiled with the arch's flags (accel/src/isa/).
#pragma once

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>

#include "kdpack/kd_packet_traversal.hpp"

namespace kdpack::simd {

/// Rays traced together by the group traversal (a 16 x 16 pixel tile).
inline constexpr int kGroupRays = 256;

/// Relative width of the margin m (64 ulps, 16 times kSplitBand of kd_tree.hpp), so that no
/// interval step or leaf cell test drops a cell the split band makes traverse_kd_packet visit.
inline constexpr float kGroupBand = 64.0f * FLT_EPSILON;

/// Smallest lane of x (x has no NaN lane).
template <class Arch>
[[gnu::always_inline]] inline float lane_min(const Floats<Arch>& x) {
#if XSIMD_WITH_AVX512F
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
        return _mm512_reduce_min_ps(x);
    else
#endif
        return reduce_min(x);
}

/// Largest lane of x (x has no NaN lane).
template <class Arch>
[[gnu::always_inline]] inline float lane_max(const Floats<Arch>& x) {
#if XSIMD_WITH_AVX512F
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
        return _mm512_reduce_max_ps(x);
    else
#endif
        return reduce_max(x);
}

/// A group of G register packets and their per-packet summaries (lane g of a summary batch
/// describes packet g).
template <class Arch, int G>
struct PacketGroup {
    static constexpr int N = kWidthOf<Arch>;
    static_assert(G % N == 0 && G <= 64, "whole summary batches, packet bits in 64 bits");
    static constexpr int B = G / N; ///< summary batches

    RayPacket<Arch> rays[G];
    HitPacket<Arch> hits[G];
    Mask<Arch> found[G];
    alignas(64) float org_lo[3][G] = {}, org_hi[3][G] = {}, inv_lo[3][G] = {}, inv_hi[3][G] = {},
                      margin[3][G] = {}, tnear[G] = {}, tfar[G] = {};
    /// Per axis and summary batch: the packets whose reciprocal-direction bounds are infinite.
    std::uint32_t unbounded[3][B] = {};

    /// Summarises packet g from its lanes rays[g].active; returns false (and leaves the
    /// packet out of the search) if none of them meets the scene box.
    bool summarize(int g, const Box3& bounds, float scale) {
        using F = Floats<Arch>;
        const F inf(kInfinity), minus_inf(-kInfinity);
        const RayPacket<Arch>& r = rays[g];
        F tn, tf;
        const Mask<Arch> alive = intersect_box(r, r.active, bounds, tn, tf);
        if (xsimd::none(alive)) return false;
        float extent = 0.0f;
        for (int a = 0; a < 3; ++a) {
            org_lo[a][g] = lane_min<Arch>(xsimd::select(alive, r.org[a], inf));
            org_hi[a][g] = lane_max<Arch>(xsimd::select(alive, r.org[a], minus_inf));
            inv_lo[a][g] = lane_min<Arch>(xsimd::select(alive, r.inv_dir[a], inf));
            inv_hi[a][g] = lane_max<Arch>(xsimd::select(alive, r.inv_dir[a], minus_inf));
            extent = std::max(extent, std::max(std::abs(org_lo[a][g]), std::abs(org_hi[a][g])));
        }
        for (int a = 0; a < 3; ++a) {
            const float inv = std::max(std::abs(inv_lo[a][g]), std::abs(inv_hi[a][g]));
            margin[a][g] = kGroupBand * (scale + extent) * inv;
            const std::uint32_t bit = std::uint32_t{1} << (g % N);
            if (inv <= FLT_MAX)
                unbounded[a][g / N] &= ~bit;
            else
                unbounded[a][g / N] |= bit;
        }
        tnear[g] = lane_min<Arch>(tn);
        tfar[g] = lane_max<Arch>(tf);
        return true;
    }

    /// Traces the lanes of the summarised packets in `packets` (sharing direction octant
    /// `octant`) through the tree as one group: interval steps at inner nodes, and at a leaf
    /// each packet whose interval reaches it tests the lanes whose ray meets the leaf's cell
    /// (grown by the margin) before their closest hit. Closest hit: updates hits and adds the
    /// lanes hit to found; AnyHit: adds the occluded lanes to found.
    template <bool AnyHit, bool Count>
    void traverse(std::span<const KdNode> nodes, std::span<const KdTree::Block> blocks,
                  const Box3& bounds, float grow, std::uint64_t packets, std::uint32_t octant,
                  PacketCounters& counters) {
        using F = Floats<Arch>;
        using M = Mask<Arch>;
        const F inf(kInfinity);
        const auto bits_of = [](const M(&m)[B]) {
            std::uint64_t bits = 0;
            for (int b = 0; b < B; ++b)
                bits |= std::uint64_t{to_bitmask(m[b])} << (b * N);
            return bits;
        };
        const auto batch_bits = [](std::uint64_t bits, int b) {
            return from_bitmask<Arch>(static_cast<std::uint32_t>(bits >> (b * N)));
        };
        struct Entry {
            F tnear[B], tfar[B], floor[B];
            Box3 cell;
            std::uint64_t active;
            std::uint32_t node;
        };
        Entry stack[kKdMaxDepth + 1];
        int top = 0;

        Mask<Arch> alive[G];
        for (std::uint64_t bits = packets; bits != 0; bits &= bits - 1) {
            const int g = std::countr_zero(bits);
            alive[g] = rays[g].active;
        }
        std::uint64_t alive_packets = packets;
        F tn[B], tf[B];
        M active[B];
        for (int b = 0; b < B; ++b) {
            tn[b] = F::load_aligned(tnear + b * N);
            tf[b] = F::load_aligned(tfar + b * N);
            active[b] = batch_bits(packets, b);
        }
        Box3 cell = bounds;
        std::uint32_t index = 0;
        for (;;) {
            const KdNode node = nodes[index];
            if (!node.is_leaf()) {
                if constexpr (Count) ++counters.inner_steps;
                const int axis = node.axis();
                const F split(node.split());
                bool any_near = false, any_far = false;
                F dlo[B], dhi[B];
                M to_near[B], to_far[B];
                for (int b = 0; b < B; ++b) {
                    // Bounds of fl(fl(split - O) * inv) over the packet's lanes, widened by m.
                    const F xlo = split - F::load_aligned(org_hi[axis] + b * N);
                    const F xhi = split - F::load_aligned(org_lo[axis] + b * N);
                    const F ilo = F::load_aligned(inv_lo[axis] + b * N);
                    const F ihi = F::load_aligned(inv_hi[axis] + b * N);
                    const F m = F::load_aligned(margin[axis] + b * N);
                    const F p0 = xlo * ilo, p1 = xlo * ihi, p2 = xhi * ilo, p3 = xhi * ihi;
                    const M unbounded_lanes =
                        from_bitmask<Arch>(unbounded[axis][b]) | (m > F(FLT_MAX));
                    dlo[b] = xsimd::select(unbounded_lanes, -inf,
                                           xsimd::min(xsimd::min(p0, p1), xsimd::min(p2, p3)) - m);
                    dhi[b] = xsimd::select(unbounded_lanes, inf,
                                           xsimd::max(xsimd::max(p0, p1), xsimd::max(p2, p3)) + m);
                    to_near[b] = and_not(active[b], dhi[b] < tn[b]);
                    to_far[b] = and_not(active[b], dlo[b] > tf[b]);
                    any_near = any_near || xsimd::any(to_near[b]);
                    any_far = any_far || xsimd::any(to_far[b]);
                }
                const bool below_first = ((octant >> axis) & 1u) == 0;
                const std::uint32_t near =
                    below_first ? node.below_child() : node.below_child() + 1;
                const std::uint32_t far = below_first ? node.below_child() + 1 : node.below_child();
                const float s = node.split();
                Box3 near_cell = cell, far_cell = cell;
                if (below_first) {
                    near_cell.hi[axis] = s;
                    far_cell.lo[axis] = s;
                } else {
                    near_cell.lo[axis] = s;
                    far_cell.hi[axis] = s;
                }
                if (any_near && any_far) {
                    Entry& e = stack[top];
                    M far_active[B];
                    for (int b = 0; b < B; ++b) {
                        const F far_tn = xsimd::max(tn[b], dlo[b]);
                        far_active[b] = to_far[b] & (far_tn <= tf[b]);
                        const F start = xsimd::select(far_active[b], far_tn, inf);
                        e.tnear[b] = far_tn;
                        e.tfar[b] = tf[b];
                        e.floor[b] = top > 0 ? xsimd::min(start, stack[top - 1].floor[b]) : start;
                    }
                    e.active = bits_of(far_active);
                    e.cell = far_cell;
                    e.node = far;
                    ++top;
                }
                if (any_near) {
                    for (int b = 0; b < B; ++b) {
                        tf[b] = xsimd::min(tf[b], dhi[b]);
                        active[b] = to_near[b] & (tn[b] <= tf[b]);
                    }
                    cell = near_cell;
                    index = near;
                    continue;
                }
                if (any_far) {
                    for (int b = 0; b < B; ++b) {
                        tn[b] = xsimd::max(tn[b], dlo[b]);
                        active[b] = to_far[b] & (tn[b] <= tf[b]);
                    }
                    cell = far_cell;
                    index = far;
                    continue;
                }
            } else {
                if constexpr (Count) ++counters.leaves;
                const std::uint32_t first_block = node.first_block();
                const std::uint32_t end = first_block + node.block_count();
                alignas(64) float floor[G];
                if constexpr (!AnyHit) {
                    for (int b = 0; b < B; ++b)
                        (top > 0 ? stack[top - 1].floor[b] : inf).store_aligned(floor + b * N);
                }
                Box3 grown = cell;
                for (int a = 0; a < 3; ++a) {
                    grown.lo[a] -= grow;
                    grown.hi[a] += grow;
                }
                for (std::uint64_t bits = end > first_block ? bits_of(active) & alive_packets : 0;
                     bits != 0; bits &= bits - 1) {
                    const int g = std::countr_zero(bits);
                    const RayPacket<Arch>& r = rays[g];
                    HitPacket<Arch>& h = hits[g];
                    F enter, exit;
                    M lanes = intersect_box(r, alive[g], grown, enter, exit);
                    if constexpr (!AnyHit) narrow(lanes, enter <= h.t);
                    if (xsimd::none(lanes)) continue;
                    if constexpr (Count)
                        counters.active_lane_steps += std::popcount(to_bitmask(lanes));
                    M hit_lanes(false);
                    for (std::uint32_t blk = first_block; blk < end; ++blk) {
                        const KdTree::Block& block = blocks[blk];
                        if constexpr (Count) {
                            const int real = block.count();
                            counters.triangle_tests += real;
                            counters.lane_triangle_tests +=
                                static_cast<std::uint64_t>(real) * std::popcount(to_bitmask(lanes));
                        }
                        const M hit = intersect_block<AnyHit>(r, lanes, block, h);
                        hit_lanes = hit_lanes | hit;
                        if constexpr (AnyHit) {
                            lanes = and_not(lanes, hit);
                            if (xsimd::none(lanes)) break;
                        }
                    }
                    found[g] = found[g] | hit_lanes;
                    if constexpr (AnyHit)
                        alive[g] = and_not(alive[g], hit_lanes);
                    else
                        alive[g] = and_not(alive[g], found[g] & (h.t <= F(floor[g])));
                    if (xsimd::none(alive[g])) alive_packets &= ~(std::uint64_t{1} << g);
                }
                if (alive_packets == 0) return;
            }

            // Pop the next cell that a packet with live lanes takes part in.
            for (;;) {
                if (top == 0) return;
                --top;
                const Entry& e = stack[top];
                if ((e.active & alive_packets) == 0) continue;
                for (int b = 0; b < B; ++b) {
                    tn[b] = e.tnear[b];
                    tf[b] = e.tfar[b];
                    active[b] = batch_bits(e.active & alive_packets, b);
                }
                cell = e.cell;
                index = e.node;
                break;
            }
        }
    }
};

/// Traces lanes valid[i] != 0 of the memory packets `rays` (W lanes each) as groups of up to
/// kGroupRays rays (G = kGroupRays / N register packets). Closest hit (`hits` non-null,
/// hits[m] belongs to rays[m]): records hits the Embree way. Occlusion (`hits` null): sets
/// tfar = -inf in the occluded lanes. Other lanes are left untouched. Lanes with a zero
/// direction are not traced (a defined miss), as in trace_memory_packet.
template <bool AnyHit, bool Count, class Arch, int W>
void trace_packet_group(const KdTree& tree, std::span<kdpack::RayPacket<W>> rays,
                        kdpack::HitPacket<W>* hits, const int* valid, PacketTraversalStats* stats) {
    constexpr int N = kWidthOf<Arch>;
    constexpr int G = kGroupRays / N;
    constexpr int kPerMemory = W / N; // register packets per memory packet
    static_assert(W % N == 0, "the memory packet is a whole number of register packets");
    if (tree.blocks().empty()) return;
    const std::size_t count = rays.size() * kPerMemory; // register packets in all
    PacketGroup<Arch, G> group;
    const Floats<Arch> zero(0.0f);
    const float scale = tree.coordinate_scale();
    for (std::size_t first = 0; first < count; first += G) {
        const int n = static_cast<int>(std::min<std::size_t>(G, count - first));
        std::uint64_t packets = 0;
        std::uint32_t negative[3][G];
        std::uint32_t remaining[G];
        for (int g = 0; g < n; ++g) {
            const std::size_t j = first + static_cast<std::size_t>(g);
            const std::size_t m = j / kPerMemory;
            const int lane0 = static_cast<int>(j % kPerMemory) * N;
            std::uint32_t bits = 0;
            for (int i = 0; i < N; ++i)
                bits |= std::uint32_t{valid[m * W + static_cast<std::size_t>(lane0 + i)] != 0}
                        << (lane0 + i);
            remaining[g] = 0;
            if (bits == 0) continue;
            RayPacket<Arch>& r = group.rays[g];
            r = load_rays<Arch>(rays[m], bits, lane0);
            narrow(r.active, (r.dir[0] != zero) | (r.dir[1] != zero) | (r.dir[2] != zero));
            remaining[g] = to_bitmask(r.active);
            if constexpr (Count) stats->rays += std::popcount(remaining[g]);
            if (remaining[g] == 0) continue;
            packets |= std::uint64_t{1} << g;
            group.hits[g] =
                AnyHit ? HitPacket<Arch>::none() : load_hits<Arch>(rays[m], hits[m], lane0);
            group.found[g] = Mask<Arch>(false);
            for (int a = 0; a < 3; ++a)
                negative[a][g] = sign_bits<Arch>(r.dir[a]);
        }
        // One traversal per direction octant present in the group.
        for (std::uint64_t left = packets; left != 0;) {
            const int g0 = std::countr_zero(left);
            const int lane = std::countr_zero(remaining[g0]);
            std::uint32_t octant = 0;
            for (int a = 0; a < 3; ++a)
                octant |= ((negative[a][g0] >> lane) & 1u) << a;
            std::uint64_t members = 0;
            for (std::uint64_t bits = left; bits != 0; bits &= bits - 1) {
                const int g = std::countr_zero(bits);
                std::uint32_t lanes = remaining[g];
                for (int a = 0; a < 3; ++a)
                    lanes &= ((octant >> a) & 1u) ? negative[a][g] : ~negative[a][g];
                group.rays[g].active = from_bitmask<Arch>(lanes);
                remaining[g] &= ~lanes;
                if (lanes != 0) members |= std::uint64_t{1} << g;
                if (remaining[g] == 0) left &= ~(std::uint64_t{1} << g);
            }
            for (std::uint64_t bits = members; bits != 0; bits &= bits - 1) {
                const int g = std::countr_zero(bits);
                if (!group.summarize(g, tree.clip_bounds(), scale))
                    members &= ~(std::uint64_t{1} << g);
            }
            if (members == 0) continue;
            PacketCounters counters;
            group.template traverse<AnyHit, Count>(tree.nodes(), tree.blocks(), tree.clip_bounds(),
                                                   kGroupBand * scale, members, octant, counters);
            if constexpr (Count) {
                stats->packets += std::popcount(members);
                stats->inner_steps += counters.inner_steps;
                stats->leaves += counters.leaves;
                stats->triangle_tests += counters.triangle_tests;
                stats->lane_triangle_tests += counters.lane_triangle_tests;
                stats->active_lane_steps += counters.active_lane_steps;
            }
        }
        for (std::uint64_t bits = packets; bits != 0; bits &= bits - 1) {
            const int g = std::countr_zero(bits);
            const std::size_t j = first + static_cast<std::size_t>(g);
            const std::size_t m = j / kPerMemory;
            const int lane0 = static_cast<int>(j % kPerMemory) * N;
            if constexpr (AnyHit) {
                detail::store_lanes<Arch>(rays[m].tfar, lane0, group.found[g],
                                          Floats<Arch>(-kInfinity));
            } else {
                store_hits(group.hits[g], group.found[g], rays[m], hits[m], lane0);
            }
        }
    }
}

} // namespace kdpack::simd
