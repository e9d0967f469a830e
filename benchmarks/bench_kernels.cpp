// kdpack-bench-kernels: throughput of every SIMD ray kernel against its scalar reference
// (vectorization guard, layer 3; docs/vectorization.md).
//
// Every kernel of kdpack::KernelTable<W>, for W = 4, 8, 16, runs twice on the same inputs:
// the scalar table (Isa::scalar, a loop over lanes) and the ISA of that width (sse4, avx2,
// avx512) when this CPU runs it. Benchmarks are named <kernel>/w<W>/<isa>.
//
// Inputs, identical for every width: 256 random rays through a slab holding 64 random
// triangles, a box and a sphere; about 47 %, 38 % and 36 % of the rays hit them (counter
// ray_hit_rate). A kernel touches at most ~30 KB (packets, hits, triangles or blocks), so it
// runs from L1/L2.
//
// Validate before timing (../shared/STYLE.md, practice 11): each benchmark first runs its kernel and
// the scalar table over all its inputs and stops with SkipWithError unless every output bit
// agrees (the kernels are bit-identical to the references, docs/numerics.md).
//
// items_per_second counts ray-primitive tests as the scalar reference performs them: every
// (ray, triangle) pair for closest hit, the pairs up to each ray's first hit for any hit
// (tests_per_round). An ISA's rate over the scalar rate of the same kernel and width is
// therefore its speedup; benchmarks/kernel_speedup.py prints that table from the JSON output.
//
// --count=<benchmark name> [--rounds=N] runs that kernel N rounds (default 100) without
// timing and prints the number of tests: under `valgrind --tool=callgrind --toggle-collect=
// <kernel function>` the collected Ir divided by it is instructions per test
// (kernel_speedup.py --callgrind does this for every kernel valgrind can execute).
#include <benchmark/benchmark.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/sphere.hpp"
#include "kdpack/triangle_accel.hpp"

namespace {

using namespace kdpack;

constexpr int kRays = 256;
constexpr int kTriangles = 64;
constexpr std::uint32_t kSeed = 20240611;

// ---- The scene and the rays (shared by every width) ----------------------------------------

struct Scene {
    std::vector<PrecomputedTriangle> triangles;
    std::vector<Ray> rays;
    Box3 box;
    Sphere sphere;
};

/// Rays from the square [-1, 1]^2 at z = 0 to the square [-1, 1]^2 at z = 12; triangles of
/// size ~0.55 with centres in [-1, 1]^2 x [2, 10] and random orientation (so all three
/// projection axes occur, z most often). Sizes are set for 35-50 % of the rays hitting.
Scene make_scene() {
    std::mt19937 rng(kSeed);
    auto uniform = [&rng](float lo, float hi) {
        return std::uniform_real_distribution<float>(lo, hi)(rng);
    };
    Scene s;
    while (s.triangles.size() < kTriangles) {
        const Point3 c{uniform(-1, 1), uniform(-1, 1), uniform(2, 10)};
        auto corner = [&] {
            return c + Vec3{uniform(-0.3f, 0.3f), uniform(-0.3f, 0.3f), uniform(-0.15f, 0.15f)};
        };
        const auto tri = precompute_triangle(corner(), corner(), corner(),
                                             static_cast<std::uint32_t>(s.triangles.size()));
        if (tri) s.triangles.push_back(*tri);
    }
    for (int i = 0; i < kRays; ++i) {
        const Point3 from{uniform(-1, 1), uniform(-1, 1), 0.0f};
        const Point3 to{uniform(-1, 1), uniform(-1, 1), 12.0f};
        s.rays.push_back({from, normalize(to - from), 0.0f, 100.0f});
    }
    s.box = {{-0.33f, -0.33f, 4.0f}, {0.33f, 0.33f, 6.0f}};
    s.sphere = {{0.0f, 0.0f, 5.0f}, 0.42f};
    return s;
}

// ---- What a W-wide kernel reads and writes ---------------------------------------------------

/// The scene in W-wide form: packets of consecutive rays and k-uniform blocks.
template <int W>
struct Inputs {
    const Scene* scene;
    AlignedVector<RayPacket<W>> packets;
    TriangleBlockVector<W> blocks;
    std::vector<PrecomputedTriangle> block_order; ///< real block lanes in storage order

    explicit Inputs(const Scene& s) : scene(&s), packets(kRays / W) {
        for (int i = 0; i < kRays; ++i)
            set_ray(packets[i / W], i % W, s.rays[i]);
        append_blocks<W>(blocks, s.triangles);
        for (const TriangleBlock<W>& b : blocks)
            for (int i = 0; i < W; ++i)
                if ((b.valid_mask >> i) & 1u) block_order.push_back(b.lane(i));
    }
};

/// Everything the kernels write, value-initialised so that two runs compare bit for bit.
template <int W>
struct Outputs {
    AlignedVector<RayPacket<W>> rays; ///< copies of the input packets; tfar takes closest hits
    AlignedVector<HitPacket<W>> hits;
    AlignedVector<IntervalPacket<W>> intervals;
    std::vector<Hit> ray_hits;
    std::vector<std::uint32_t> masks; ///< per packet (lane bits) or per ray (0/1)

    explicit Outputs(const Inputs<W>& in)
        : rays(in.packets), hits(in.packets.size()), intervals(in.packets.size()), ray_hits(kRays),
          masks(kRays) {
        for (HitPacket<W>& h : hits)
            clear_hits(h);
    }
    /// Packet p back to "no hit yet": the window end and prim_id, the only state closest-hit
    /// kernels read back (the rest is overwritten or ignored).
    void reset(const Inputs<W>& in, std::size_t p) {
        std::memcpy(rays[p].tfar, in.packets[p].tfar, sizeof(rays[p].tfar));
        std::memset(hits[p].prim_id, 0xff, sizeof(hits[p].prim_id)); // kInvalidPrim
    }
    /// Lanes or rays that hit, out of kRays.
    double hit_rate() const {
        int hit = 0;
        for (std::uint32_t m : masks)
            hit += std::popcount(m);
        return static_cast<double>(hit) / kRays;
    }
};

template <class T, class A>
bool same_bytes(const std::vector<T, A>& a, const std::vector<T, A>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <int W>
bool same_outputs(const Outputs<W>& a, const Outputs<W>& b) {
    return same_bytes(a.rays, b.rays) && same_bytes(a.hits, b.hits) &&
           same_bytes(a.intervals, b.intervals) && same_bytes(a.ray_hits, b.ray_hits) &&
           same_bytes(a.masks, b.masks);
}

// ---- The kernels, one round over all inputs each ------------------------------------------

/// Tests the scalar any-hit reference performs for `ray` over `tris` in order: up to and
/// including the first hit.
std::size_t tests_until_hit(const Ray& ray, std::span<const PrecomputedTriangle> tris) {
    std::size_t tests = 0;
    for (const PrecomputedTriangle& tri : tris) {
        ++tests;
        Hit unbounded;
        if (intersect(tri, ray, unbounded)) break;
    }
    return tests;
}

std::size_t any_hit_tests(const Scene& s, std::span<const PrecomputedTriangle> order) {
    std::size_t tests = 0;
    for (const Ray& ray : s.rays)
        tests += tests_until_hit(ray, order);
    return tests;
}

/// One benchmarked kernel: a round over all inputs with a given table, and the number of
/// ray-primitive tests the scalar reference performs in that round.
template <int W>
struct KernelCase {
    const char* name; ///< the Kernels<W> member
    std::function<void(const KernelTable<W>&, const Inputs<W>&, Outputs<W>&)> round;
    std::function<std::size_t(const Inputs<W>&)> tests;
};

template <int W>
std::vector<KernelCase<W>> kernel_cases() {
    using K = KernelTable<W>;
    using In = Inputs<W>;
    using Out = Outputs<W>;
    constexpr std::uint32_t all = (1u << W) - 1u; // every lane active
    const auto every_pair = [](const In&) { return std::size_t{kRays} * kTriangles; };
    const auto one_per_ray = [](const In&) { return std::size_t{kRays}; };
    return {
        {"intersect_packet_triangles",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p) {
                 out.reset(in, p);
                 out.masks[p] = k.intersect_packet_triangles(out.rays[p], out.hits[p], all,
                                                             in.scene->triangles);
             }
         },
         every_pair},
        {"occluded_packet_triangles",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p)
                 out.masks[p] =
                     k.occluded_packet_triangles(in.packets[p], all, in.scene->triangles);
         },
         [](const In& in) { return any_hit_tests(*in.scene, in.scene->triangles); }},
        {"intersect_ray_blocks",
         [](const K& k, const In& in, Out& out) {
             for (int r = 0; r < kRays; ++r) {
                 out.ray_hits[r] = Hit{};
                 out.masks[r] =
                     k.intersect_ray_blocks(in.scene->rays[r], out.ray_hits[r], in.blocks);
             }
         },
         every_pair},
        {"occluded_ray_blocks",
         [](const K& k, const In& in, Out& out) {
             for (int r = 0; r < kRays; ++r)
                 out.masks[r] = k.occluded_ray_blocks(in.scene->rays[r], in.blocks);
         },
         [](const In& in) { return any_hit_tests(*in.scene, in.block_order); }},
        {"intersect_packet_blocks",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p) {
                 out.reset(in, p);
                 out.masks[p] = k.intersect_packet_blocks(out.rays[p], out.hits[p], all, in.blocks);
             }
         },
         every_pair},
        {"occluded_packet_blocks",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p)
                 out.masks[p] = k.occluded_packet_blocks(in.packets[p], all, in.blocks);
         },
         [](const In& in) { return any_hit_tests(*in.scene, in.block_order); }},
        {"intersect_packet_box",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p)
                 out.masks[p] =
                     k.intersect_packet_box(in.packets[p], all, in.scene->box, out.intervals[p]);
         },
         one_per_ray},
        {"intersect_packet_sphere",
         [](const K& k, const In& in, Out& out) {
             for (std::size_t p = 0; p < in.packets.size(); ++p)
                 out.masks[p] = k.intersect_packet_sphere(in.packets[p], all, in.scene->sphere,
                                                          out.intervals[p]);
         },
         one_per_ray},
    };
}

// ---- Benchmarks and the instruction-count driver ---------------------------------------------

constexpr Isa isa_of_width(int w) {
    return w == 4 ? Isa::sse4 : w == 8 ? Isa::avx2 : Isa::avx512;
}

std::string benchmark_name(const char* kernel, int w, Isa isa) {
    return std::string(kernel) + "/w" + std::to_string(w) + "/" + std::string(isa_name(isa));
}

template <int W>
void run_benchmark(benchmark::State& state, const KernelCase<W>& c, const Inputs<W>& in, Isa isa) {
    const KernelTable<W>& table = kernels<W>(isa);
    Outputs<W> expected(in), got(in);
    c.round(kernels<W>(Isa::scalar), in, expected);
    c.round(table, in, got);
    if (!same_outputs(expected, got)) {
        state.SkipWithError("outputs differ from the scalar reference");
        return;
    }
    for (auto _ : state) {
        c.round(table, in, got);
        benchmark::ClobberMemory();
    }
    const std::size_t tests = c.tests(in);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * tests));
    state.counters["tests_per_round"] = static_cast<double>(tests);
    state.counters["ray_hit_rate"] = expected.hit_rate();
}

template <int W>
void register_width(const Inputs<W>& in) {
    for (const KernelCase<W>& c : kernel_cases<W>())
        for (Isa isa : {Isa::scalar, isa_of_width(W)}) {
            if (!isa_supported(isa)) continue;
            benchmark::RegisterBenchmark(
                benchmark_name(c.name, W, isa).c_str(),
                [c, &in, isa](benchmark::State& state) { run_benchmark<W>(state, c, in, isa); });
        }
}

/// --count mode: runs benchmark `name` `rounds` times; false if no benchmark has that name.
template <int W>
bool count_tests(const Inputs<W>& in, std::string_view name, int rounds) {
    for (const KernelCase<W>& c : kernel_cases<W>())
        for (Isa isa : {Isa::scalar, isa_of_width(W)}) {
            if (benchmark_name(c.name, W, isa) != name) continue;
            const KernelTable<W>& table = kernels<W>(isa); // throws if unsupported
            Outputs<W> out(in);
            for (int r = 0; r < rounds; ++r)
                c.round(table, in, out);
            std::printf("%s tests=%zu\n", std::string(name).c_str(), rounds * c.tests(in));
            return true;
        }
    return false;
}

/// Value of "--key=value" in argv, removed from argv; empty if absent.
std::string take_option(int& argc, char** argv, std::string_view key) {
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        if (arg.size() > key.size() && arg.substr(0, key.size()) == key && arg[key.size()] == '=') {
            std::string value(arg.substr(key.size() + 1));
            for (int j = i; j + 1 < argc; ++j)
                argv[j] = argv[j + 1];
            --argc;
            return value;
        }
    }
    return {};
}

} // namespace

int main(int argc, char** argv) {
    try {
        const std::string count = take_option(argc, argv, "--count");
        const std::string rounds = take_option(argc, argv, "--rounds");
        static const Scene scene = make_scene();
        static const Inputs<4> in4(scene);
        static const Inputs<8> in8(scene);
        static const Inputs<16> in16(scene);
        if (!count.empty()) {
            const int n = rounds.empty() ? 100 : std::atoi(rounds.c_str());
            if (count_tests(in4, count, n) || count_tests(in8, count, n) ||
                count_tests(in16, count, n))
                return 0;
            std::fprintf(stderr, "no benchmark named '%s'\n", count.c_str());
            return 2;
        }
        for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512})
            if (!isa_supported(isa))
                std::fprintf(stderr, "note: %s not supported here; its benchmarks are not run\n",
                             std::string(isa_name(isa)).c_str());
        register_width(in4);
        register_width(in8);
        register_width(in16);
        benchmark::AddCustomContext("kdpack.rays", std::to_string(kRays));
        benchmark::AddCustomContext("kdpack.triangles", std::to_string(kTriangles));
        benchmark::Initialize(&argc, argv);
        if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-bench-kernels: %s\n", e.what());
        return 1;
    }
}
