// Ray streams: arbitrary rays grouped into coherent packets, traced, and scattered back.
//
// The stream is cut into chunks of kChunk rays. Each chunk is sorted (LSD radix sort) by a
// 30-bit key: the direction octant, then the Morton code of the origin on a 512^3 grid over
// the scene box. Runs of up to W consecutive sorted rays of one octant (W = the ISA's native
// width) become sign-coherent packets; up to kGroupRays / W consecutive packets of one octant
// are traced as one group (the group traversal, traversal/packet_traversal.hpp) or, with
// Coherence::incoherent, packet by packet, and each lane's result is written to its ray's
// input index, so results come back in input order whatever
// the input order was. The octant is what packet traversal needs; the origin order makes
// packets of rays that start close together, which is what incoherent (shuffled, secondary)
// input lacks.
// Scratch: per thread, grown once to the chunk size (thread_local), so a stream call does not
// allocate after a thread's first call and concurrent calls share nothing.
// docs/traversal.md has the measurements behind the key and the chunk size.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "scene_state.hpp"

namespace kdpack {
namespace {

/// Rays sorted together. Larger chunks give more coherent packets for incoherent input
/// (docs/traversal.md has the measurement); the scratch is 16 bytes per ray of a chunk.
constexpr std::size_t kChunk = 65536;

/// Bits of the sort key: 3 for the direction octant above 27 for the origin's Morton code.
constexpr int kMortonBits = 27;

/// Bit a set iff the direction's component a has its sign bit set (the octant the packet
/// traversal needs to be shared; -0 counts as negative, as in traversal/packet_traversal.hpp).
std::uint32_t octant_of(const Ray& ray) {
    return std::uint32_t{std::signbit(ray.direction.x)} |
           std::uint32_t{std::signbit(ray.direction.y)} << 1 |
           std::uint32_t{std::signbit(ray.direction.z)} << 2;
}

/// The 9 bits of v spread to every third bit (bit i -> bit 3i).
std::uint32_t spread_bits(std::uint32_t v) {
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

/// Sort key of a ray: its direction octant, then the Morton code of its origin on a 512^3
/// grid over the scene box (origins outside, or NaN, are clamped to the box).
struct RayKey {
    Point3 lo;
    Vec3 scale; ///< 512 / box extent per axis (0 for a flat axis)

    explicit RayKey(const Box3& box) : lo(box.empty() ? Point3{} : box.lo) {
        const Vec3 d = box.empty() ? Vec3{} : box.diagonal();
        for (int a = 0; a < 3; ++a)
            scale[a] = d[a] > 0.0f ? 512.0f / d[a] : 0.0f;
    }
    std::uint32_t operator()(const Ray& ray) const {
        std::uint32_t morton = 0;
        for (int a = 0; a < 3; ++a) {
            const float f = (ray.origin[a] - lo[a]) * scale[a];
            const std::uint32_t q =
                f >= 0.0f ? (f < 511.0f ? static_cast<std::uint32_t>(f) : 511u) : 0u;
            morton |= spread_bits(q) << a;
        }
        return octant_of(ray) << kMortonBits | morton;
    }
};

/// A thread's stream scratch: keys and ray indices, twice (radix sort ping-pong). Grown once
/// per thread to the chunk size and then reused by every stream call on that thread.
struct StreamScratch {
    std::vector<std::uint32_t> key, index, key_tmp, index_tmp;

    void reserve(std::size_t n) {
        if (key.size() >= n) return;
        key.resize(n);
        index.resize(n);
        key_tmp.resize(n);
        index_tmp.resize(n);
    }
};

/// The calling thread's scratch, shared by every stream instantiation.
StreamScratch& thread_scratch() {
    thread_local StreamScratch scratch;
    return scratch;
}

/// Sorts index[0, n) by key[0, n) (both permuted): stable LSD radix sort, 3 passes of 10 bits.
void radix_sort(StreamScratch& s, std::size_t n) {
    constexpr int kDigitBits = 10, kBuckets = 1 << kDigitBits;
    for (int shift = 0; shift < kMortonBits + 3; shift += kDigitBits) {
        std::array<std::uint32_t, kBuckets + 1> start{};
        for (std::size_t i = 0; i < n; ++i)
            ++start[((s.key[i] >> shift) & (kBuckets - 1)) + 1];
        for (int b = 0; b < kBuckets; ++b)
            start[b + 1] += start[b];
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t to = start[(s.key[i] >> shift) & (kBuckets - 1)]++;
            s.key_tmp[to] = s.key[i];
            s.index_tmp[to] = s.index[i];
        }
        std::swap(s.key, s.key_tmp);
        std::swap(s.index, s.index_tmp);
    }
}

/// Where a stream's results go: hits (closest hit) or occlusion flags.
struct StreamOutput {
    std::span<Hit> hits;
    std::span<std::uint8_t> occluded;
};

template <bool AnyHit, int W>
void trace_stream(const KdTree& tree, const detail::PacketTracer<W>& tracer,
                  std::span<const Ray> rays, const StreamOutput& out, const QueryContext& context) {
    const bool counted = context.stats != nullptr;
    const auto group = tracer.trace_group(AnyHit, counted);
    const auto packet = tracer.trace(AnyHit, counted);
    StreamScratch& scratch = thread_scratch();
    scratch.reserve(std::min(kChunk, rays.size()));
    const RayKey key_of(tree.bounds());
    // Groups of up to kGroupRays / W packets of one octant, traced together.
    constexpr int kPackets = kGroupRays / W;
    RayPacket<W> packets[kPackets];
    HitPacket<W> hits[kPackets];
    std::uint32_t valid[kPackets], result[kPackets];
    for (std::size_t base = 0; base < rays.size(); base += kChunk) {
        const std::size_t n = std::min(kChunk, rays.size() - base);
        for (std::size_t i = 0; i < n; ++i) {
            scratch.key[i] = key_of(rays[base + i]);
            scratch.index[i] = static_cast<std::uint32_t>(base + i);
        }
        radix_sort(scratch, n);
        const std::uint32_t* order = scratch.index.data();
        const std::uint32_t* key = scratch.key.data();
        // Packets of up to W consecutive sorted rays, never straddling two octants.
        for (std::size_t first = 0; first < n;) {
            const std::uint32_t octant = key[first] >> kMortonBits;
            const std::size_t group_first = first;
            int count = 0;
            while (count < kPackets && first < n && key[first] >> kMortonBits == octant) {
                int lanes = 0;
                for (;
                     lanes < W && first + lanes < n && key[first + lanes] >> kMortonBits == octant;
                     ++lanes)
                    set_ray(packets[count], lanes, rays[order[first + lanes]]);
                valid[count++] = (1u << lanes) - 1u;
                first += lanes;
            }
            if constexpr (!AnyHit)
                for (int m = 0; m < count; ++m)
                    clear_hits(hits[m]);
            HitPacket<W>* group_hits = AnyHit ? nullptr : hits;
            if (context.coherence == Coherence::coherent)
                group(tree, packets, group_hits, valid, count, result, context.stats);
            else
                for (int m = 0; m < count; ++m)
                    result[m] = packet(tree, packets[m], AnyHit ? nullptr : &hits[m], valid[m],
                                       context.stats);
            std::size_t next = group_first;
            for (int m = 0; m < count; ++m) {
                for (int lane = 0; lane < W && ((valid[m] >> lane) & 1u); ++lane, ++next) {
                    if constexpr (AnyHit)
                        out.occluded[order[next]] = (result[m] >> lane) & 1u;
                    else
                        out.hits[order[next]] = hits[m].prim_id[lane] == kInvalidPrim
                                                    ? Hit{}
                                                    : hit_at(packets[m], hits[m], lane);
                }
            }
        }
    }
}

template <bool AnyHit>
void trace_rays_one_by_one(const Scene& scene, std::span<const Ray> rays, const StreamOutput& out,
                           const QueryContext& context) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if constexpr (AnyHit) {
            out.occluded[i] = scene.occluded(rays[i], context) ? 1 : 0;
        } else {
            Ray ray = rays[i];
            Hit hit;
            scene.intersect(ray, hit, context);
            out.hits[i] = hit;
        }
    }
}

/// The stream query on the scene's ISA: one by one on scalar, sorted packets of the native
/// width otherwise.
template <bool AnyHit>
void trace_rays(const Scene& scene, std::span<const Ray> rays, const StreamOutput& out,
                const QueryContext& context) {
    const detail::SceneState& state = detail::SceneAccess::state(scene);
    switch (state.isa) {
    case Isa::scalar:
        return trace_rays_one_by_one<AnyHit>(scene, rays, out, context);
    case Isa::sse4:
        return trace_stream<AnyHit>(state.tree, state.tracer<4>(), rays, out, context);
    case Isa::avx2:
        return trace_stream<AnyHit>(state.tree, state.tracer<8>(), rays, out, context);
    case Isa::avx512:
        return trace_stream<AnyHit>(state.tree, state.tracer<16>(), rays, out, context);
    }
}

void check_sizes(std::size_t rays, std::size_t results, const char* what) {
    if (rays != results)
        throw Error(ErrorCode::invalid_argument, std::string("Scene stream: ") + what + " has " +
                                                     std::to_string(results) + " elements for " +
                                                     std::to_string(rays) + " rays");
}

} // namespace

void Scene::intersect(std::span<const Ray> rays, std::span<Hit> hits,
                      const QueryContext& context) const {
    check_sizes(rays.size(), hits.size(), "hits");
    trace_rays<false>(*this, rays, StreamOutput{hits, {}}, context);
}

void Scene::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                     const QueryContext& context) const {
    check_sizes(rays.size(), occluded.size(), "occluded");
    trace_rays<true>(*this, rays, StreamOutput{{}, occluded}, context);
}

} // namespace kdpack
