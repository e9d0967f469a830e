// Ray streams: arbitrary rays grouped into sign-coherent packets, traced, and scattered back.
//
// The stream is cut into chunks of kChunk rays. Within a chunk the rays are binned by
// direction octant with a counting sort (stable, so the caller's order, usually already
// spatially coherent, is kept inside an octant); each octant's run is traced in packets of
// the ISA's native width W, and each lane's result is written to its ray's input index.
// The scratch (the chunk's permutation and octants, one memory packet) lives on the calling
// thread's stack, so a stream call never allocates and concurrent calls share nothing.
// docs/traversal.md has the measurements behind the chunk size and the binning key.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "isa/packet_tracer.hpp"
#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"

namespace kdpack {
namespace {

/// Rays binned together: large enough that most octant runs fill whole packets, small
/// enough that the permutation stays in L1/L2 (16 KiB).
constexpr std::size_t kChunk = 4096;

/// Bit a set iff the direction's component a has its sign bit set (the octant the packet
/// traversal needs to be shared; -0 counts as negative, as in kd_packet_traversal.hpp).
std::uint32_t octant_of(const Ray& ray) {
    return std::uint32_t{std::signbit(ray.direction.x)} |
           std::uint32_t{std::signbit(ray.direction.y)} << 1 |
           std::uint32_t{std::signbit(ray.direction.z)} << 2;
}

/// Where a stream's results go: hits (closest hit) or occlusion flags.
struct StreamOutput {
    std::span<Hit> hits;
    std::span<std::uint8_t> occluded;
};

template <bool AnyHit, int W>
void trace_stream(const KdTree& tree, const detail::PacketTracer<W>& tracer,
                  std::span<const Ray> rays, const StreamOutput& out) {
    std::array<std::uint32_t, kChunk> order;
    std::array<std::uint8_t, kChunk> octant;
    RayPacket<W> packet;
    HitPacket<W> hits;
    for (std::size_t base = 0; base < rays.size(); base += kChunk) {
        const std::size_t n = std::min(kChunk, rays.size() - base);
        // Counting sort of the chunk by octant.
        std::array<std::uint32_t, 9> start{};
        for (std::size_t i = 0; i < n; ++i) {
            octant[i] = static_cast<std::uint8_t>(octant_of(rays[base + i]));
            ++start[octant[i] + 1];
        }
        for (int o = 0; o < 8; ++o)
            start[o + 1] += start[o];
        std::array<std::uint32_t, 8> next;
        std::copy(start.begin(), start.begin() + 8, next.begin());
        for (std::size_t i = 0; i < n; ++i)
            order[next[octant[i]]++] = static_cast<std::uint32_t>(base + i);

        // Packets never straddle two octants.
        for (int o = 0; o < 8; ++o) {
            for (std::uint32_t first = start[o]; first < start[o + 1]; first += W) {
                const int lanes =
                    static_cast<int>(std::min<std::uint32_t>(W, start[o + 1] - first));
                for (int lane = 0; lane < lanes; ++lane)
                    set_ray(packet, lane, rays[order[first + lane]]);
                if constexpr (AnyHit) {
                    const std::uint32_t occluded =
                        tracer.occluded(tree, packet, nullptr, (1u << lanes) - 1u, nullptr);
                    for (int lane = 0; lane < lanes; ++lane)
                        out.occluded[order[first + lane]] = (occluded >> lane) & 1u;
                } else {
                    clear_hits(hits);
                    tracer.intersect(tree, packet, &hits, (1u << lanes) - 1u, nullptr);
                    for (int lane = 0; lane < lanes; ++lane)
                        out.hits[order[first + lane]] =
                            hits.prim_id[lane] == kInvalidPrim ? Hit{} : hit_at(packet, hits, lane);
                }
            }
        }
    }
}

template <bool AnyHit>
void trace_rays_one_by_one(const KdTree& tree, std::span<const Ray> rays, const StreamOutput& out) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if constexpr (AnyHit) {
            out.occluded[i] = tree.occluded(rays[i]) ? 1 : 0;
        } else {
            Ray ray = rays[i];
            Hit hit;
            tree.intersect(ray, hit);
            out.hits[i] = hit;
        }
    }
}

void check_sizes(std::size_t rays, std::size_t results, const char* what) {
    if (rays != results)
        throw Error(ErrorCode::invalid_argument, std::string("Scene stream: ") + what + " has " +
                                                     std::to_string(results) + " elements for " +
                                                     std::to_string(rays) + " rays");
}

} // namespace

void Scene::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    check_sizes(rays.size(), hits.size(), "hits");
    const StreamOutput out{hits, {}};
    switch (isa_) {
    case Isa::scalar:
        return trace_rays_one_by_one<false>(tree_, rays, out);
    case Isa::sse4:
        return trace_stream<false>(tree_, *tracer4_, rays, out);
    case Isa::avx2:
        return trace_stream<false>(tree_, *tracer8_, rays, out);
    case Isa::avx512:
        return trace_stream<false>(tree_, *tracer16_, rays, out);
    }
}

void Scene::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const {
    check_sizes(rays.size(), occluded.size(), "occluded");
    const StreamOutput out{{}, occluded};
    switch (isa_) {
    case Isa::scalar:
        return trace_rays_one_by_one<true>(tree_, rays, out);
    case Isa::sse4:
        return trace_stream<true>(tree_, *tracer4_, rays, out);
    case Isa::avx2:
        return trace_stream<true>(tree_, *tracer8_, rays, out);
    case Isa::avx512:
        return trace_stream<true>(tree_, *tracer16_, rays, out);
    }
}

} // namespace kdpack
