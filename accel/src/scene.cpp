// Scene: construction (ISA choice, strict validation, kd-tree build), single-ray and packet
// queries, and the ISA -> packet-tracer table. Streams are in stream.cpp.
#include "kdpack/scene.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "isa/packet_tracer.hpp"
#include "kdpack/error.hpp"

namespace kdpack {
namespace detail {
namespace {

/// The scalar fallback: the single-ray traversal, lane by lane. A lane with a valid prim_id
/// takes only hits strictly before its tfar, as the SIMD kernels do (kdpack/packet.hpp).
template <bool AnyHit, bool Count, int W>
std::uint32_t trace_lanes(const KdTree& tree, RayPacket<W>& rays, HitPacket<W>* hits,
                          std::uint32_t valid, PacketTraversalStats* stats) {
    std::uint32_t result = 0;
    for (std::uint32_t bits = valid; bits != 0; bits &= bits - 1) {
        const int i = std::countr_zero(bits);
        Ray ray = ray_at(rays, i);
        KdTraversalStats counted;
        bool hit;
        if constexpr (AnyHit) {
            hit = Count ? tree.occluded(ray, counted) : tree.occluded(ray);
        } else {
            if (hits->prim_id[i] != kInvalidPrim) ray.tmax = std::nextafter(ray.tmax, -kInfinity);
            Hit found;
            hit = Count ? tree.intersect(ray, found, counted) : tree.intersect(ray, found);
            if (hit) set_hit(rays, *hits, i, found);
        }
        if (hit) result |= 1u << i;
        if constexpr (Count) {
            const std::uint64_t visits = counted.inner_steps + counted.leaves;
            stats->rays += 1;
            stats->packets += visits > 0 ? 1 : 0;
            stats->inner_steps += counted.inner_steps;
            stats->leaves += counted.leaves;
            stats->triangle_tests += counted.triangle_tests;
            stats->lane_triangle_tests += counted.triangle_tests;
            stats->active_lane_steps += visits;
        }
    }
    return result;
}

template <int W>
constexpr PacketTracer<W> scalar_tracer() {
    constexpr bool kCount = KdTree::kStatsEnabled;
    return {Isa::scalar,
            &trace_lanes<false, false, W>,
            &trace_lanes<true, false, W>,
            &trace_lanes<false, kCount, W>,
            &trace_lanes<true, kCount, W>,
            &trace_one_by_one<&trace_lanes<false, false, W>, W>,
            &trace_one_by_one<&trace_lanes<true, false, W>, W>,
            &trace_one_by_one<&trace_lanes<false, kCount, W>, W>,
            &trace_one_by_one<&trace_lanes<true, kCount, W>, W>};
}

constexpr PacketTracer<4> kScalar4 = scalar_tracer<4>();
constexpr PacketTracer<8> kScalar8 = scalar_tracer<8>();
constexpr PacketTracer<16> kScalar16 = scalar_tracer<16>();

} // namespace

template <>
const PacketTracer<4>& packet_tracer<4>(Isa isa) {
    return isa == Isa::scalar ? kScalar4 : sse4::kTracer4;
}

template <>
const PacketTracer<8>& packet_tracer<8>(Isa isa) {
    switch (isa) {
    case Isa::scalar:
        return kScalar8;
    case Isa::sse4:
        return sse4::kTracer8;
    default:
        return avx2::kTracer8;
    }
}

template <>
const PacketTracer<16>& packet_tracer<16>(Isa isa) {
    switch (isa) {
    case Isa::scalar:
        return kScalar16;
    case Isa::sse4:
        return sse4::kTracer16;
    case Isa::avx2:
        return avx2::kTracer16;
    default:
        return avx512::kTracer16;
    }
}

} // namespace detail

namespace {

/// SceneOptions::strict: a triangle with a NaN/Inf vertex coordinate is an error. Buffer
/// lengths and index ranges are left to KdTree::build, which reports them.
void reject_non_finite(const MeshView& mesh) {
    const std::size_t vertices = mesh.vertex_count();
    for (std::size_t tri = 0; tri < mesh.triangle_count(); ++tri) {
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[3 * tri + c];
            if (v >= vertices || is_finite(mesh.vertex(v))) continue;
            throw Error(ErrorCode::invalid_mesh, "triangle " + std::to_string(tri) +
                                                     " has a non-finite coordinate at vertex " +
                                                     std::to_string(v) + " (SceneOptions::strict)");
        }
    }
}

Isa choose_isa(const SceneOptions& options) {
    if (!options.isa) return selected_isa();
    require_isa(*options.isa);
    return *options.isa;
}

template <int W>
std::uint32_t lane_bits(std::span<const int, std::size_t(W)> valid) {
    std::uint32_t bits = 0;
    for (int i = 0; i < W; ++i)
        bits |= std::uint32_t{valid[i] != 0} << i;
    return bits;
}

template <int W>
void mark_occluded(RayPacket<W>& rays, std::uint32_t occluded) {
    for (; occluded != 0; occluded &= occluded - 1)
        rays.tfar[std::countr_zero(occluded)] = -kInfinity;
}

} // namespace

Scene::Scene()
    : tracer4_(&detail::packet_tracer<4>(Isa::scalar)),
      tracer8_(&detail::packet_tracer<8>(Isa::scalar)),
      tracer16_(&detail::packet_tracer<16>(Isa::scalar)) {}

Scene::Scene(const MeshView& mesh, const SceneOptions& options) : isa_(choose_isa(options)) {
    if (options.strict) reject_non_finite(mesh);
    tree_ = KdTree::build(mesh, options.build, options.watertight);
    tracer4_ = &detail::packet_tracer<4>(isa_);
    tracer8_ = &detail::packet_tracer<8>(isa_);
    tracer16_ = &detail::packet_tracer<16>(isa_);
}

bool Scene::intersect(Ray& ray, Hit& hit) const {
    return tree_.intersect(ray, hit);
}

bool Scene::occluded(const Ray& ray) const {
    return tree_.occluded(ray);
}

template <int W>
const detail::PacketTracer<W>& Scene::tracer() const {
    if constexpr (W == 4) return *tracer4_;
    if constexpr (W == 8) return *tracer8_;
    if constexpr (W == 16) return *tracer16_;
}

template <int W>
void Scene::intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                      std::span<const int, std::size_t(W)> valid) const {
    tracer<W>().intersect(tree_, rays, &hits, lane_bits<W>(valid), nullptr);
}

template <int W>
void Scene::occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid) const {
    mark_occluded(rays, tracer<W>().occluded(tree_, rays, nullptr, lane_bits<W>(valid), nullptr));
}

template <int W>
void Scene::intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                      std::span<const int, std::size_t(W)> valid,
                      PacketTraversalStats& stats) const {
    tracer<W>().intersect_counted(tree_, rays, &hits, lane_bits<W>(valid), &stats);
}

template <int W>
void Scene::occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                     PacketTraversalStats& stats) const {
    mark_occluded(rays,
                  tracer<W>().occluded_counted(tree_, rays, nullptr, lane_bits<W>(valid), &stats));
}

namespace {

/// The group queries' argument check: one hit packet per ray packet, W valid flags per packet.
template <int W>
void check_group(std::size_t packets, std::size_t hits, std::size_t valid) {
    if (hits != packets || valid != packets * W)
        throw Error(ErrorCode::invalid_argument, "packet group: " + std::to_string(packets) +
                                                     " ray packets need as many hit "
                                                     "packets and " +
                                                     std::to_string(packets * W) +
                                                     " valid flags, got " + std::to_string(hits) +
                                                     " and " + std::to_string(valid));
}

/// Traces a group query's packets kGroupRays rays at a time with `trace` (a PacketTracer's
/// TraceGroup); occlusion (`hits` null) marks the occluded lanes.
template <int W>
void trace_group(typename detail::PacketTracer<W>::TraceGroup trace, const KdTree& tree,
                 std::span<RayPacket<W>> rays, HitPacket<W>* hits, std::span<const int> valid,
                 PacketTraversalStats* stats) {
    constexpr std::size_t kPackets = kGroupRays / W;
    for (std::size_t m = 0; m < rays.size(); m += kPackets) {
        const std::size_t count = std::min(kPackets, rays.size() - m);
        std::uint32_t bits[kPackets], result[kPackets];
        for (std::size_t k = 0; k < count; ++k)
            bits[k] = lane_bits<W>(valid.subspan((m + k) * W).template first<W>());
        trace(tree, &rays[m], hits ? &hits[m] : nullptr, bits, static_cast<int>(count), result,
              stats);
        if (!hits)
            for (std::size_t k = 0; k < count; ++k)
                mark_occluded(rays[m + k], result[k]);
    }
}

} // namespace

template <int W>
void Scene::intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                      std::span<const int> valid) const {
    check_group<W>(rays.size(), hits.size(), valid.size());
    trace_group<W>(tracer<W>().group_intersect, tree_, rays, hits.data(), valid, nullptr);
}

template <int W>
void Scene::occluded(std::span<RayPacket<W>> rays, std::span<const int> valid) const {
    check_group<W>(rays.size(), rays.size(), valid.size());
    trace_group<W>(tracer<W>().group_occluded, tree_, rays, nullptr, valid, nullptr);
}

template <int W>
void Scene::intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                      std::span<const int> valid, PacketTraversalStats& stats) const {
    check_group<W>(rays.size(), hits.size(), valid.size());
    trace_group<W>(tracer<W>().group_intersect_counted, tree_, rays, hits.data(), valid, &stats);
}

template <int W>
void Scene::occluded(std::span<RayPacket<W>> rays, std::span<const int> valid,
                     PacketTraversalStats& stats) const {
    check_group<W>(rays.size(), rays.size(), valid.size());
    trace_group<W>(tracer<W>().group_occluded_counted, tree_, rays, nullptr, valid, &stats);
}

#define KDPACK_GROUP_QUERIES(W)                                                                    \
    template void Scene::intersect<W>(std::span<RayPacket<W>>, std::span<HitPacket<W>>,            \
                                      std::span<const int>) const;                                 \
    template void Scene::occluded<W>(std::span<RayPacket<W>>, std::span<const int>) const;         \
    template void Scene::intersect<W>(std::span<RayPacket<W>>, std::span<HitPacket<W>>,            \
                                      std::span<const int>, PacketTraversalStats&) const;          \
    template void Scene::occluded<W>(std::span<RayPacket<W>>, std::span<const int>,                \
                                     PacketTraversalStats&) const;
KDPACK_GROUP_QUERIES(4)
KDPACK_GROUP_QUERIES(8)
KDPACK_GROUP_QUERIES(16)
#undef KDPACK_GROUP_QUERIES

template void Scene::intersect<4>(RayPacket<4>&, HitPacket<4>&, std::span<const int, 4>) const;
template void Scene::intersect<8>(RayPacket<8>&, HitPacket<8>&, std::span<const int, 8>) const;
template void Scene::intersect<16>(RayPacket<16>&, HitPacket<16>&, std::span<const int, 16>) const;
template void Scene::occluded<4>(RayPacket<4>&, std::span<const int, 4>) const;
template void Scene::occluded<8>(RayPacket<8>&, std::span<const int, 8>) const;
template void Scene::occluded<16>(RayPacket<16>&, std::span<const int, 16>) const;
template void Scene::intersect<4>(RayPacket<4>&, HitPacket<4>&, std::span<const int, 4>,
                                  PacketTraversalStats&) const;
template void Scene::intersect<8>(RayPacket<8>&, HitPacket<8>&, std::span<const int, 8>,
                                  PacketTraversalStats&) const;
template void Scene::intersect<16>(RayPacket<16>&, HitPacket<16>&, std::span<const int, 16>,
                                   PacketTraversalStats&) const;
template void Scene::occluded<4>(RayPacket<4>&, std::span<const int, 4>,
                                 PacketTraversalStats&) const;
template void Scene::occluded<8>(RayPacket<8>&, std::span<const int, 8>,
                                 PacketTraversalStats&) const;
template void Scene::occluded<16>(RayPacket<16>&, std::span<const int, 16>,
                                  PacketTraversalStats&) const;

} // namespace kdpack
