// Declarations of one ISA's entry points (documented in Kernels<W>, kernels.hpp). Included
// by kdpack/simd/kernels.hpp inside namespace kdpack::simd::<isa>, where kWidth is defined;
// kernels/src/simd/entry_points.inc holds the one definition compiled per ISA.
// Not a standalone header: no include guard, no includes.

std::uint32_t intersect_packet_triangles(kdpack::RayPacket<kWidth>& rays, kdpack::HitPacket<kWidth>& hits,
                                         std::uint32_t active,
                                         std::span<const PrecomputedTriangle> tris);
std::uint32_t occluded_packet_triangles(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                        std::span<const PrecomputedTriangle> tris);
bool intersect_ray_blocks(const Ray& ray, Hit& hit,
                          std::span<const TriangleBlock<kWidth>> blocks);
bool occluded_ray_blocks(const Ray& ray, std::span<const TriangleBlock<kWidth>> blocks);
std::uint32_t intersect_packet_blocks(kdpack::RayPacket<kWidth>& rays, kdpack::HitPacket<kWidth>& hits,
                                      std::uint32_t active,
                                      std::span<const TriangleBlock<kWidth>> blocks);
std::uint32_t occluded_packet_blocks(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                     std::span<const TriangleBlock<kWidth>> blocks);
std::uint32_t intersect_packet_box(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                   const Box3& box, kdpack::IntervalPacket<kWidth>& out);
std::uint32_t intersect_packet_sphere(const kdpack::RayPacket<kWidth>& rays, std::uint32_t active,
                                      const Sphere& sphere, kdpack::IntervalPacket<kWidth>& out);

/// This ISA's table (what kernels<kWidth>(isa) returns).
extern const Kernels<kWidth> kTable;
