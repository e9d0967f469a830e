// The memory-packet wrappers of the watertight kernels for one arch; included only by the
// per-ISA TUs watertight_<isa>.cpp, which are compiled with that ISA's flags.
#pragma once

#include "kdpack/simd/triangle_watertight_kernels.hpp"
#include "watertight_table.hpp"

namespace kdpack::test::watertight {

using namespace kdpack::simd;

template <class Arch>
constexpr int W = kWidthOf<Arch>;

template <class Arch>
std::uint32_t intersect_packet_triangles(kdpack::RayPacket<W<Arch>>& rays,
                                         kdpack::HitPacket<W<Arch>>& hits, std::uint32_t active,
                                         std::span<const WatertightTriangle> tris) {
    const auto r = load_rays<Arch>(rays, active);
    const auto w = prepare_watertight(r);
    auto h = load_hits<Arch>(rays, hits);
    Mask<Arch> updated(false);
    for (const WatertightTriangle& tri : tris)
        updated = updated | intersect_watertight_triangle<false>(w, r.active, tri, h);
    store_hits(h, updated, rays, hits);
    return to_bitmask(updated);
}

template <class Arch>
std::uint32_t occluded_packet_triangles(const kdpack::RayPacket<W<Arch>>& rays,
                                        std::uint32_t active,
                                        std::span<const WatertightTriangle> tris) {
    const auto r = load_rays<Arch>(rays, active);
    const auto w = prepare_watertight(r);
    auto h = simd::HitPacket<Arch>::none();
    Mask<Arch> lanes = r.active, occluded(false);
    for (const WatertightTriangle& tri : tris) {
        const Mask<Arch> hit = intersect_watertight_triangle<true>(w, lanes, tri, h);
        occluded = occluded | hit;
        lanes = and_not(lanes, hit);
        if (xsimd::none(lanes)) break;
    }
    return to_bitmask(occluded);
}

template <class Arch>
bool intersect_ray_blocks(const Ray& ray, Hit& hit,
                          std::span<const WatertightBlock<W<Arch>>> blocks) {
    const WatertightRay w = prepare_watertight(ray);
    bool found = false;
    for (const auto& block : blocks)
        found = intersect_watertight_block<false, Arch>(w, block, hit) || found;
    return found;
}

template <class Arch>
bool occluded_ray_blocks(const Ray& ray, std::span<const WatertightBlock<W<Arch>>> blocks) {
    const WatertightRay w = prepare_watertight(ray);
    Hit none;
    for (const auto& block : blocks)
        if (intersect_watertight_block<true, Arch>(w, block, none)) return true;
    return false;
}

template <class Arch>
std::uint32_t intersect_packet_blocks(kdpack::RayPacket<W<Arch>>& rays,
                                      kdpack::HitPacket<W<Arch>>& hits, std::uint32_t active,
                                      std::span<const WatertightBlock<W<Arch>>> blocks) {
    const auto r = load_rays<Arch>(rays, active);
    const auto w = prepare_watertight(r);
    auto h = load_hits<Arch>(rays, hits);
    Mask<Arch> updated(false);
    for (const auto& block : blocks)
        updated = updated | intersect_watertight_block<false>(w, r.active, block, h);
    store_hits(h, updated, rays, hits);
    return to_bitmask(updated);
}

template <class Arch>
std::uint32_t occluded_packet_blocks(const kdpack::RayPacket<W<Arch>>& rays, std::uint32_t active,
                                     std::span<const WatertightBlock<W<Arch>>> blocks) {
    const auto r = load_rays<Arch>(rays, active);
    const auto w = prepare_watertight(r);
    auto h = simd::HitPacket<Arch>::none();
    Mask<Arch> lanes = r.active, occluded(false);
    for (const auto& block : blocks) {
        const Mask<Arch> hit = intersect_watertight_block<true>(w, lanes, block, h);
        occluded = occluded | hit;
        lanes = and_not(lanes, hit);
        if (xsimd::none(lanes)) break;
    }
    return to_bitmask(occluded);
}

template <class Arch>
void prepare(const kdpack::RayPacket<W<Arch>>& rays, PreparedRows<W<Arch>>& out) {
    const auto w = prepare_watertight(load_rays<Arch>(rays, first_lanes(W<Arch>)));
    w.sx.store_aligned(out.sx);
    w.sy.store_aligned(out.sy);
    w.sz.store_aligned(out.sz);
    w.tmin.store_aligned(out.tmin);
    w.tmax.store_aligned(out.tmax);
    const auto axis = [](const Mask<Arch>(&is)[3], std::uint32_t* row) {
        const std::uint32_t y = to_bitmask(is[1]), z = to_bitmask(is[2]);
        for (int i = 0; i < W<Arch>; ++i)
            row[i] = ((y >> i) & 1u) ? 1u : ((z >> i) & 1u) ? 2u : 0u;
    };
    axis(w.kx, out.kx);
    axis(w.ky, out.ky);
    axis(w.kz, out.kz);
}

template <class Arch>
const WatertightTable<W<Arch>>& table() {
    static const WatertightTable<W<Arch>> t{intersect_packet_triangles<Arch>,
                                            occluded_packet_triangles<Arch>,
                                            intersect_ray_blocks<Arch>,
                                            occluded_ray_blocks<Arch>,
                                            intersect_packet_blocks<Arch>,
                                            occluded_packet_blocks<Arch>,
                                            prepare<Arch>};
    return t;
}

} // namespace kdpack::test::watertight
