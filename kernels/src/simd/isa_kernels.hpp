// The kernel entry points of one ISA (KernelTable, kdpack/kernels.hpp), written once over the
// registry's arch (isa_traits.hpp) and instantiated once per ISA by the TU that
// cmake/KdpackIsa.cmake generates from isa_kernels.cpp.in with that ISA's flags. The loops
// over triangles, blocks and lanes live here, in the named member functions, so that the
// object code of each entry point holds its whole hot loop (the vectorization guard,
// tests/simd/check_vectorization.cmake, inspects IsaKernels<...>::* symbols); the register
// kernels they call are always_inline.
//
// Include only from a translation unit compiled with the ISA's flags.
#pragma once

#include <cstdint>
#include <span>

#include "kdpack/kernels.hpp"
#include "simd/isa_traits.hpp"
#include "simd/packet.hpp"
#include "simd/slab_kernels.hpp"
#include "simd/sphere_kernels.hpp"
#include "simd/triangle_kernels.hpp"
#include "simd/triangle_watertight_kernels.hpp"

namespace kdpack::simd {

/// The entry points of `I` at its native width.
template <Isa I>
struct IsaKernels {
    using Arch = typename IsaTraits<I>::Arch;
    static constexpr int W = IsaTraits<I>::kWidth;
    static_assert(kWidthOf<Arch> == W, "the registry's width is the arch's");
    using Rays = kdpack::RayPacket<W>;
    using Hits = kdpack::HitPacket<W>;

    // Closest hit: every triangle (or block lane) against the packet in storage order, the
    // hits kept in registers and stored once. Any hit: stops as soon as every lane is
    // occluded, `open` being the lanes not yet occluded.

    static std::uint32_t intersect_packet_triangles(Rays& rays, Hits& hits, std::uint32_t active,
                                                    std::span<const PrecomputedTriangle> tris) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        HitPacket<Arch> h = load_hits<Arch>(rays, hits);
        Mask<Arch> updated = no_lanes<Arch>();
        for (const PrecomputedTriangle& tri : tris)
            updated = updated | intersect_triangle<false>(r, r.active, tri, h);
        store_hits(h, updated, rays, hits);
        return to_bitmask(updated);
    }

    static std::uint32_t occluded_packet_triangles(const Rays& rays, std::uint32_t active,
                                                   std::span<const PrecomputedTriangle> tris) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        HitPacket<Arch> h = HitPacket<Arch>::none();
        Mask<Arch> open = r.active;
        for (const PrecomputedTriangle& tri : tris) {
            if (xsimd::none(open)) break;
            open = and_not(open, intersect_triangle<true>(r, open, tri, h));
        }
        return to_bitmask(and_not(r.active, open));
    }

    static bool intersect_ray_blocks(const Ray& ray, Hit& hit,
                                     std::span<const TriangleBlock<W>> blocks) {
        bool found = false;
        for (const TriangleBlock<W>& block : blocks)
            found |= intersect_block<false, Arch>(ray, block, hit);
        return found;
    }

    static bool occluded_ray_blocks(const Ray& ray, std::span<const TriangleBlock<W>> blocks) {
        Hit unbounded;
        for (const TriangleBlock<W>& block : blocks)
            if (intersect_block<true, Arch>(ray, block, unbounded)) return true;
        return false;
    }

    static std::uint32_t intersect_packet_blocks(Rays& rays, Hits& hits, std::uint32_t active,
                                                 std::span<const TriangleBlock<W>> blocks) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        HitPacket<Arch> h = load_hits<Arch>(rays, hits);
        Mask<Arch> updated = no_lanes<Arch>();
        for (const TriangleBlock<W>& block : blocks)
            updated = updated | intersect_block<false>(r, r.active, block, h);
        store_hits(h, updated, rays, hits);
        return to_bitmask(updated);
    }

    static std::uint32_t occluded_packet_blocks(const Rays& rays, std::uint32_t active,
                                                std::span<const TriangleBlock<W>> blocks) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        HitPacket<Arch> h = HitPacket<Arch>::none();
        Mask<Arch> open = r.active;
        for (const TriangleBlock<W>& block : blocks) {
            if (xsimd::none(open)) break;
            open = and_not(open, intersect_block<true>(r, open, block, h));
        }
        return to_bitmask(and_not(r.active, open));
    }

    // The watertight test: the rays are sheared once per call (prepare_watertight).

    static std::uint32_t
    intersect_packet_watertight_triangles(Rays& rays, Hits& hits, std::uint32_t active,
                                          std::span<const WatertightTriangle> tris) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        const WatertightPacket<Arch> w = prepare_watertight(r);
        HitPacket<Arch> h = load_hits<Arch>(rays, hits);
        Mask<Arch> updated = no_lanes<Arch>();
        for (const WatertightTriangle& tri : tris)
            updated = updated | intersect_watertight_triangle<false>(w, r.active, tri, h);
        store_hits(h, updated, rays, hits);
        return to_bitmask(updated);
    }

    static std::uint32_t
    occluded_packet_watertight_triangles(const Rays& rays, std::uint32_t active,
                                         std::span<const WatertightTriangle> tris) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        const WatertightPacket<Arch> w = prepare_watertight(r);
        HitPacket<Arch> h = HitPacket<Arch>::none();
        Mask<Arch> open = r.active;
        for (const WatertightTriangle& tri : tris) {
            if (xsimd::none(open)) break;
            open = and_not(open, intersect_watertight_triangle<true>(w, open, tri, h));
        }
        return to_bitmask(and_not(r.active, open));
    }

    static bool intersect_ray_watertight_blocks(const Ray& ray, Hit& hit,
                                                std::span<const WatertightBlock<W>> blocks) {
        const WatertightRay w = prepare_watertight(ray);
        bool found = false;
        for (const WatertightBlock<W>& block : blocks)
            found |= intersect_watertight_block<false, Arch>(w, block, hit);
        return found;
    }

    static bool occluded_ray_watertight_blocks(const Ray& ray,
                                               std::span<const WatertightBlock<W>> blocks) {
        const WatertightRay w = prepare_watertight(ray);
        Hit unbounded;
        for (const WatertightBlock<W>& block : blocks)
            if (intersect_watertight_block<true, Arch>(w, block, unbounded)) return true;
        return false;
    }

    static std::uint32_t
    intersect_packet_watertight_blocks(Rays& rays, Hits& hits, std::uint32_t active,
                                       std::span<const WatertightBlock<W>> blocks) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        const WatertightPacket<Arch> w = prepare_watertight(r);
        HitPacket<Arch> h = load_hits<Arch>(rays, hits);
        Mask<Arch> updated = no_lanes<Arch>();
        for (const WatertightBlock<W>& block : blocks)
            updated = updated | intersect_watertight_block<false>(w, r.active, block, h);
        store_hits(h, updated, rays, hits);
        return to_bitmask(updated);
    }

    static std::uint32_t
    occluded_packet_watertight_blocks(const Rays& rays, std::uint32_t active,
                                      std::span<const WatertightBlock<W>> blocks) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        const WatertightPacket<Arch> w = prepare_watertight(r);
        HitPacket<Arch> h = HitPacket<Arch>::none();
        Mask<Arch> open = r.active;
        for (const WatertightBlock<W>& block : blocks) {
            if (xsimd::none(open)) break;
            open = and_not(open, intersect_watertight_block<true>(w, open, block, h));
        }
        return to_bitmask(and_not(r.active, open));
    }

    static std::uint32_t intersect_packet_box(const Rays& rays, std::uint32_t active,
                                              const Box3& box, IntervalPacket<W>& out) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        Floats<Arch> enter, exit;
        const Mask<Arch> hit = intersect_box(r, r.active, box, enter, exit);
        store_intervals(enter, exit, out);
        return to_bitmask(hit);
    }

    static std::uint32_t intersect_packet_sphere(const Rays& rays, std::uint32_t active,
                                                 const Sphere& sphere, IntervalPacket<W>& out) {
        const RayPacket<Arch> r = load_rays<Arch>(rays, active);
        Floats<Arch> enter, exit;
        const Mask<Arch> hit = intersect_sphere(r, r.active, sphere, enter, exit);
        store_intervals(enter, exit, out);
        return to_bitmask(hit);
    }

    static constexpr KernelTable<W> kTable = {
        I,
        &intersect_packet_triangles,
        &occluded_packet_triangles,
        &intersect_ray_blocks,
        &occluded_ray_blocks,
        &intersect_packet_blocks,
        &occluded_packet_blocks,
        &intersect_packet_watertight_triangles,
        &occluded_packet_watertight_triangles,
        &intersect_ray_watertight_blocks,
        &occluded_ray_watertight_blocks,
        &intersect_packet_watertight_blocks,
        &occluded_packet_watertight_blocks,
        &intersect_packet_box,
        &intersect_packet_sphere,
    };
};

} // namespace kdpack::simd
