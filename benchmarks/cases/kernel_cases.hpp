// The kernel cases: every entry point of kdpack::KernelTable<W> as one round over fixed
// inputs, with the number of ray-primitive tests the scalar reference performs in it. Shared
// by kdpack-bench-kernels (which times them, docs/vectorization.md, layer 3) and
// kdpack-count-instructions (which counts their instructions under callgrind, layer 4), so
// that both measure the same work.
//
// Inputs, identical for every width: 256 random rays through a slab holding 64 random
// triangles (as precomputed projection terms and as watertight vertices), a box and a sphere;
// about 47 %, 38 % and 36 % of the rays hit them. A kernel touches at most ~30 KB (packets,
// hits, triangles or blocks), so it runs from L1/L2.
//
// The unit is the ray-primitive test as the scalar reference performs it: every (ray,
// triangle) pair for closest hit, the pairs up to each ray's first hit for any hit, one per
// ray for box and sphere. An ISA's rate over the scalar rate of the same kernel and width is
// therefore its speedup for the same work.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack/triangle_accel.hpp"
#include "kdpack/triangle_watertight.hpp"

namespace kdpack::cases {

inline constexpr int kKernelRays = 256;
inline constexpr int kKernelTriangles = 64;

/// The primitives and rays every width's kernels run on.
struct KernelScene {
    std::vector<PrecomputedTriangle> triangles;
    std::vector<WatertightTriangle> watertight; ///< the same triangles, by their vertices
    std::vector<Ray> rays;
    Box3 box;
    Sphere sphere;
};

/// Rays from the square [-1, 1]^2 at z = 0 to the square [-1, 1]^2 at z = 12; triangles of
/// size ~0.55 with centres in [-1, 1]^2 x [2, 10] and random orientation (so all three
/// projection axes occur, z most often). Sizes are set for 35-50 % of the rays hitting.
inline KernelScene make_kernel_scene() {
    std::mt19937 rng(20240611);
    auto uniform = [&rng](float lo, float hi) {
        return std::uniform_real_distribution<float>(lo, hi)(rng);
    };
    KernelScene s;
    while (s.triangles.size() < kKernelTriangles) {
        const Point3 c{uniform(-1, 1), uniform(-1, 1), uniform(2, 10)};
        auto corner = [&] {
            return c + Vec3{uniform(-0.3f, 0.3f), uniform(-0.3f, 0.3f), uniform(-0.15f, 0.15f)};
        };
        const Point3 a = corner(), b = corner(), d = corner();
        const auto prim = static_cast<std::uint32_t>(s.triangles.size());
        const auto tri = precompute_triangle(a, b, d, prim);
        if (!tri) continue;
        s.triangles.push_back(*tri);
        s.watertight.push_back({a, b, d, prim});
    }
    for (int i = 0; i < kKernelRays; ++i) {
        const Point3 from{uniform(-1, 1), uniform(-1, 1), 0.0f};
        const Point3 to{uniform(-1, 1), uniform(-1, 1), 12.0f};
        s.rays.push_back({from, normalize(to - from), 0.0f, 100.0f});
    }
    s.box = {{-0.33f, -0.33f, 4.0f}, {0.33f, 0.33f, 6.0f}};
    s.sphere = {{0.0f, 0.0f, 5.0f}, 0.42f};
    return s;
}

/// The scene in W-wide form: packets of consecutive rays and blocks of both triangle forms.
template <int W>
struct KernelInputs {
    const KernelScene* scene;
    AlignedVector<RayPacket<W>> packets;
    TriangleBlockVector<W> blocks;
    WatertightBlockVector<W> watertight_blocks;
    /// The real block lanes in storage order (k-uniform blocks reorder the triangles).
    std::vector<PrecomputedTriangle> block_order;
    std::vector<WatertightTriangle> watertight_block_order;

    explicit KernelInputs(const KernelScene& s) : scene(&s), packets(kKernelRays / W) {
        for (int i = 0; i < kKernelRays; ++i)
            set_ray(packets[i / W], i % W, s.rays[i]);
        append_blocks<W>(blocks, s.triangles);
        append_watertight_blocks<W>(watertight_blocks, s.watertight);
        real_lanes(blocks, block_order);
        real_lanes(watertight_blocks, watertight_block_order);
    }

  private:
    template <class Blocks, class Tri>
    static void real_lanes(const Blocks& blocks, std::vector<Tri>& out) {
        for (const auto& b : blocks)
            for (int i = 0; i < W; ++i)
                if ((b.valid_mask >> i) & 1u) out.push_back(b.lane(i));
    }
};

/// Everything the kernels write, value-initialised so that two runs compare bit for bit.
template <int W>
struct KernelOutputs {
    AlignedVector<RayPacket<W>> rays; ///< copies of the input packets; tfar takes closest hits
    AlignedVector<HitPacket<W>> hits;
    AlignedVector<IntervalPacket<W>> intervals;
    std::vector<Hit> ray_hits;
    std::vector<std::uint32_t> masks; ///< per packet (lane bits) or per ray (0/1)

    explicit KernelOutputs(const KernelInputs<W>& in)
        : rays(in.packets), hits(in.packets.size()), intervals(in.packets.size()),
          ray_hits(kKernelRays), masks(kKernelRays) {
        for (HitPacket<W>& h : hits)
            clear_hits(h);
    }
    /// Packet p back to "no hit yet": the window end and prim_id, the only state closest-hit
    /// kernels read back (the rest is overwritten or ignored).
    void reset(const KernelInputs<W>& in, std::size_t p) {
        std::memcpy(rays[p].tfar, in.packets[p].tfar, sizeof(rays[p].tfar));
        std::memset(hits[p].prim_id, 0xff, sizeof(hits[p].prim_id)); // kInvalidPrim
    }
    /// Lanes or rays that hit, out of kKernelRays.
    double hit_rate() const {
        int hit = 0;
        for (std::uint32_t m : masks)
            hit += std::popcount(m);
        return static_cast<double>(hit) / kKernelRays;
    }
};

template <class T, class A>
bool same_bytes(const std::vector<T, A>& a, const std::vector<T, A>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// Whether two rounds wrote the same bits (the SIMD kernels reproduce the scalar references
/// exactly, docs/numerics.md).
template <int W>
bool same_outputs(const KernelOutputs<W>& a, const KernelOutputs<W>& b) {
    return same_bytes(a.rays, b.rays) && same_bytes(a.hits, b.hits) &&
           same_bytes(a.intervals, b.intervals) && same_bytes(a.ray_hits, b.ray_hits) &&
           same_bytes(a.masks, b.masks);
}

/// The scalar reference of either triangle form on one ray.
inline bool reference_test(const PrecomputedTriangle& tri, const Ray& ray, Hit& hit) {
    return intersect(tri, ray, hit);
}
inline bool reference_test(const WatertightTriangle& tri, const Ray& ray, Hit& hit) {
    return intersect(tri, prepare_watertight(ray), hit);
}

/// Tests the scalar any-hit reference performs over `tris` in order, summed over the rays:
/// for each ray, up to and including its first hit.
template <class Tri>
std::size_t any_hit_tests(const KernelScene& s, std::span<const Tri> tris) {
    std::size_t tests = 0;
    for (const Ray& ray : s.rays)
        for (const Tri& tri : tris) {
            ++tests;
            Hit unbounded;
            if (reference_test(tri, ray, unbounded)) break;
        }
    return tests;
}

/// One kernel: a round over all inputs with a given table, and the number of ray-primitive
/// tests the scalar reference performs in that round.
template <int W>
struct KernelCase {
    const char* name; ///< the KernelTable<W> member
    std::function<void(const KernelTable<W>&, const KernelInputs<W>&, KernelOutputs<W>&)> round;
    std::function<std::size_t(const KernelInputs<W>&)> tests;
};

/// The six entry points of one triangle test (projection or watertight) and their inputs, so
/// that both tests get the same six cases.
template <int W, bool Watertight>
struct TriangleTest;

template <int W>
struct TriangleTest<W, false> {
    using K = KernelTable<W>;
    static constexpr const char* names[6] = {
        "intersect_packet_triangles", "occluded_packet_triangles", "intersect_ray_blocks",
        "occluded_ray_blocks",        "intersect_packet_blocks",   "occluded_packet_blocks"};
    static constexpr auto intersect_packet = &K::intersect_packet_triangles;
    static constexpr auto occluded_packet = &K::occluded_packet_triangles;
    static constexpr auto intersect_ray_blocks = &K::intersect_ray_blocks;
    static constexpr auto occluded_ray_blocks = &K::occluded_ray_blocks;
    static constexpr auto intersect_packet_blocks = &K::intersect_packet_blocks;
    static constexpr auto occluded_packet_blocks = &K::occluded_packet_blocks;
    static const auto& triangles(const KernelInputs<W>& in) { return in.scene->triangles; }
    static const auto& blocks(const KernelInputs<W>& in) { return in.blocks; }
    static const auto& block_order(const KernelInputs<W>& in) { return in.block_order; }
};

template <int W>
struct TriangleTest<W, true> {
    using K = KernelTable<W>;
    static constexpr const char* names[6] = {
        "intersect_packet_watertight_triangles", "occluded_packet_watertight_triangles",
        "intersect_ray_watertight_blocks",       "occluded_ray_watertight_blocks",
        "intersect_packet_watertight_blocks",    "occluded_packet_watertight_blocks"};
    static constexpr auto intersect_packet = &K::intersect_packet_watertight_triangles;
    static constexpr auto occluded_packet = &K::occluded_packet_watertight_triangles;
    static constexpr auto intersect_ray_blocks = &K::intersect_ray_watertight_blocks;
    static constexpr auto occluded_ray_blocks = &K::occluded_ray_watertight_blocks;
    static constexpr auto intersect_packet_blocks = &K::intersect_packet_watertight_blocks;
    static constexpr auto occluded_packet_blocks = &K::occluded_packet_watertight_blocks;
    static const auto& triangles(const KernelInputs<W>& in) { return in.scene->watertight; }
    static const auto& blocks(const KernelInputs<W>& in) { return in.watertight_blocks; }
    static const auto& block_order(const KernelInputs<W>& in) { return in.watertight_block_order; }
};

template <int W, bool Watertight>
void add_triangle_cases(std::vector<KernelCase<W>>& cases) {
    using T = TriangleTest<W, Watertight>;
    using K = KernelTable<W>;
    using In = KernelInputs<W>;
    using Out = KernelOutputs<W>;
    constexpr std::uint32_t all = (1u << W) - 1u; // every lane active
    const auto every_pair = [](const In&) { return std::size_t{kKernelRays} * kKernelTriangles; };
    const auto until_hit = [](const In& in) {
        return any_hit_tests(*in.scene, std::span(T::block_order(in)));
    };
    cases.push_back({T::names[0],
                     [](const K& k, const In& in, Out& out) {
                         for (std::size_t p = 0; p < in.packets.size(); ++p) {
                             out.reset(in, p);
                             out.masks[p] = (k.*T::intersect_packet)(out.rays[p], out.hits[p], all,
                                                                     T::triangles(in));
                         }
                     },
                     every_pair});
    cases.push_back(
        {T::names[1],
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p)
                 out.masks[p] = (k.*T::occluded_packet)(in.packets[p], all, T::triangles(in));
         },
         [](const In& in) { return any_hit_tests(*in.scene, std::span(T::triangles(in))); }});
    cases.push_back({T::names[2],
                     [](const K& k, const In& in, Out& out) {
                         for (int r = 0; r < kKernelRays; ++r) {
                             out.ray_hits[r] = Hit{};
                             out.masks[r] = (k.*T::intersect_ray_blocks)(
                                 in.scene->rays[r], out.ray_hits[r], T::blocks(in));
                         }
                     },
                     every_pair});
    cases.push_back({T::names[3],
                     [](const K& k, const In& in, Out& out) {
                         for (int r = 0; r < kKernelRays; ++r)
                             out.masks[r] =
                                 (k.*T::occluded_ray_blocks)(in.scene->rays[r], T::blocks(in));
                     },
                     until_hit});
    cases.push_back({T::names[4],
                     [](const K& k, const In& in, Out& out) {
                         for (std::size_t p = 0; p < in.packets.size(); ++p) {
                             out.reset(in, p);
                             out.masks[p] = (k.*T::intersect_packet_blocks)(
                                 out.rays[p], out.hits[p], all, T::blocks(in));
                         }
                     },
                     every_pair});
    cases.push_back({T::names[5],
                     [](const K& k, const In& in, Out& out) {
                         for (std::size_t p = 0; p < in.packets.size(); ++p)
                             out.masks[p] =
                                 (k.*T::occluded_packet_blocks)(in.packets[p], all, T::blocks(in));
                     },
                     until_hit});
}

/// Every entry point of KernelTable<W>, in table order.
template <int W>
std::vector<KernelCase<W>> kernel_cases() {
    using K = KernelTable<W>;
    using In = KernelInputs<W>;
    using Out = KernelOutputs<W>;
    constexpr std::uint32_t all = (1u << W) - 1u;
    const auto one_per_ray = [](const In&) { return std::size_t{kKernelRays}; };
    std::vector<KernelCase<W>> cases;
    add_triangle_cases<W, false>(cases);
    add_triangle_cases<W, true>(cases);
    cases.push_back({"intersect_packet_box",
                     [](const K& k, const In& in, Out& out) {
                         for (std::size_t p = 0; p < in.packets.size(); ++p)
                             out.masks[p] = k.intersect_packet_box(in.packets[p], all,
                                                                   in.scene->box, out.intervals[p]);
                     },
                     one_per_ray});
    cases.push_back({"intersect_packet_sphere",
                     [](const K& k, const In& in, Out& out) {
                         for (std::size_t p = 0; p < in.packets.size(); ++p)
                             out.masks[p] = k.intersect_packet_sphere(
                                 in.packets[p], all, in.scene->sphere, out.intervals[p]);
                     },
                     one_per_ray});
    return cases;
}

} // namespace kdpack::cases
