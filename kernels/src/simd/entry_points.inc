// The definitions of one ISA's entry points, written once and compiled once per ISA: each
// isa_<name>.cpp includes this file inside namespace kdpack::simd::<name>, after defining
// `using Arch = <xsimd arch>;` (kWidth comes from kdpack/simd/kernels.hpp). The loops over
// triangles, blocks and lanes live here, in the named functions, so that the object code of
// each entry point holds its whole hot loop (the vectorization guard inspects it); the
// register kernels they call are always_inline.
// Not a standalone file: no include guard, no includes.

static_assert(kWidthOf<Arch> == kWidth, "the arch must have the namespace's width");

std::uint32_t intersect_packet_triangles(kdpack::RayPacket<kWidth>& rays, kdpack::HitPacket<kWidth>& hits,
                                         std::uint32_t active,
                                         std::span<const PrecomputedTriangle> tris) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    simd::HitPacket<Arch> h = load_hits<Arch>(rays, hits);
    Mask<Arch> updated(false);
    for (const PrecomputedTriangle& tri : tris)
        updated = updated | intersect_triangle<false>(r, r.active, tri, h);
    store_hits(h, updated, rays, hits);
    return to_bitmask(updated);
}

std::uint32_t occluded_packet_triangles(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                        std::span<const PrecomputedTriangle> tris) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    simd::HitPacket<Arch> h = simd::HitPacket<Arch>::none();
    Mask<Arch> open = r.active; // lanes not yet occluded
    for (const PrecomputedTriangle& tri : tris) {
        if (xsimd::none(open)) break;
        open = and_not(open, intersect_triangle<true>(r, open, tri, h));
    }
    return to_bitmask(and_not(r.active, open));
}

bool intersect_ray_blocks(const Ray& ray, Hit& hit,
                          std::span<const TriangleBlock<kWidth>> blocks) {
    bool found = false;
    for (const TriangleBlock<kWidth>& block : blocks)
        found |= intersect_block<false, Arch>(ray, block, hit);
    return found;
}

bool occluded_ray_blocks(const Ray& ray, std::span<const TriangleBlock<kWidth>> blocks) {
    Hit unbounded;
    for (const TriangleBlock<kWidth>& block : blocks)
        if (intersect_block<true, Arch>(ray, block, unbounded)) return true;
    return false;
}

std::uint32_t intersect_packet_blocks(kdpack::RayPacket<kWidth>& rays, kdpack::HitPacket<kWidth>& hits,
                                      std::uint32_t active,
                                      std::span<const TriangleBlock<kWidth>> blocks) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    simd::HitPacket<Arch> h = load_hits<Arch>(rays, hits);
    Mask<Arch> updated(false);
    for (const TriangleBlock<kWidth>& block : blocks)
        updated = updated | intersect_block<false>(r, r.active, block, h);
    store_hits(h, updated, rays, hits);
    return to_bitmask(updated);
}

std::uint32_t occluded_packet_blocks(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                     std::span<const TriangleBlock<kWidth>> blocks) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    simd::HitPacket<Arch> h = simd::HitPacket<Arch>::none();
    Mask<Arch> open = r.active;
    for (const TriangleBlock<kWidth>& block : blocks) {
        if (xsimd::none(open)) break;
        open = and_not(open, intersect_block<true>(r, open, block, h));
    }
    return to_bitmask(and_not(r.active, open));
}

std::uint32_t intersect_packet_box(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                   const Box3& box, kdpack::IntervalPacket<kWidth>& out) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    Floats<Arch> enter, exit;
    const Mask<Arch> hit = intersect_box(r, r.active, box, enter, exit);
    store_intervals(enter, exit, out);
    return to_bitmask(hit);
}

std::uint32_t intersect_packet_sphere(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                      const Sphere& sphere, kdpack::IntervalPacket<kWidth>& out) {
    const simd::RayPacket<Arch> r = load_rays<Arch>(rays, active);
    Floats<Arch> enter, exit;
    const Mask<Arch> hit = intersect_sphere(r, r.active, sphere, enter, exit);
    store_intervals(enter, exit, out);
    return to_bitmask(hit);
}

const Kernels<kWidth> kTable = {
    kIsa,
    &intersect_packet_triangles,
    &occluded_packet_triangles,
    &intersect_ray_blocks,
    &occluded_ray_blocks,
    &intersect_packet_blocks,
    &occluded_packet_blocks,
    &intersect_packet_box,
    &intersect_packet_sphere,
};
