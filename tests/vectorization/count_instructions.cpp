// kdpack-count-instructions: the hot loops of one ISA on fixed small inputs, each as its own
// callgrind region (benchmarks/cases/callgrind_region.hpp), for the instruction-count guard
// (instruction_guard.py here) and the vectorization report (benchmarks/vectorization_report.py).
// docs/vectorization.md, layer 4.
//
//   kdpack-count-instructions --isa scalar|sse4|avx2|avx512 [--width 4|8|16]
//                             [--only kernels|traversal]
//   kdpack-count-instructions --supported    (the ISAs this machine runs, one per line)
//
// Cases, each printed as "case <name> units=<n> unit=<test|ray>":
//   kernel/<entry point>  one round of every KernelTable<W> entry point over the kernel cases
//                         (benchmarks/cases/kernel_cases.hpp), per ray-primitive test; W is
//                         the ISA's width (--width for scalar, default 4);
//   traversal/<form>/<closest|occluded>  single rays, 16-wide packets, coherent groups of
//                         16-wide packets and the stream (benchmarks/cases/traversal_forms.hpp)
//                         on the built-in scene below, per ray.
// Every case first runs uncounted and is checked (kernels bit for bit against the scalar
// table, traversal against the single-ray traversal), so that only correct code is counted
// and the counted run pays no first-call costs. Exit status: 0, 1 on a disagreement or a bad
// argument, 3 when the ISA cannot run here.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "callgrind_region.hpp"
#include "kernel_cases.hpp"
#include "traversal_forms.hpp"

namespace {

using namespace kdpack;

constexpr int kImage = 64; // kImage^2 primary rays

/// Deterministic coordinates on every machine and compiler: splitmix64 steps turned into
/// multiples of 2^-24 (exact in float), no std distributions.
struct Hash {
    std::uint64_t state;
    float unit() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15u);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
        return static_cast<float>((z ^ (z >> 31)) >> 40) * 0x1p-24f;
    }
};

/// A 48 x 48 heightfield over x, z in [0, 1] (4,608 triangles, heights in [0, 0.1] on a
/// 1/64 grid) and 512 small triangles floating above it: enough for a kd-tree of a few
/// levels with both large and small leaves, small enough to build in milliseconds.
Scene make_scene(Isa isa) {
    constexpr int n = 48;
    Hash hash{2026};
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;
    for (int z = 0; z <= n; ++z)
        for (int x = 0; x <= n; ++x) {
            const float height = static_cast<float>(static_cast<int>(hash.unit() * 7)) / 64;
            positions.insert(positions.end(), {float(x) / n, height, float(z) / n});
        }
    for (std::uint32_t z = 0; z < n; ++z)
        for (std::uint32_t x = 0; x < n; ++x) {
            const std::uint32_t v = z * (n + 1) + x;
            indices.insert(indices.end(), {v, v + 1, v + n + 1, v + 1, v + n + 2, v + n + 1});
        }
    for (int t = 0; t < 512; ++t) {
        const float cx = hash.unit(), cy = 0.1f + 0.2f * hash.unit(), cz = hash.unit();
        for (int c = 0; c < 3; ++c) {
            indices.push_back(static_cast<std::uint32_t>(positions.size() / 3));
            positions.insert(positions.end(),
                             {cx + 0.04f * (hash.unit() - 0.5f), cy + 0.04f * (hash.unit() - 0.5f),
                              cz + 0.04f * (hash.unit() - 0.5f)});
        }
    }
    SceneOptions options;
    options.isa = isa;
    options.build.threads = 1; // the serial build: no TBB workers under valgrind
    return Scene(positions, indices, options);
}

/// kImage^2 primary rays of a pinhole above the field looking down at it (about 5 % miss),
/// ordered as a renderer's tiles: 8 x 8 pixel blocks, each as four 4 x 4 packets in Morton
/// order, so that runs of 16 rays are packets and runs of 64 are groups.
std::vector<Ray> primary_rays() {
    const Point3 eye{0.5f, 0.9f, -0.45f};
    const Vec3 forward = normalize(Point3{0.5f, 0.0f, 0.55f} - eye);
    const Vec3 right = normalize(cross(Vec3{0, 1, 0}, forward));
    const Vec3 up = cross(forward, right);
    std::vector<Ray> rays;
    for (int by = 0; by < kImage; by += 8)
        for (int bx = 0; bx < kImage; bx += 8)
            for (int q = 0; q < 4; ++q)
                for (int i = 0; i < 16; ++i) {
                    const int x = bx + 4 * (q & 1) + i % 4, y = by + 4 * (q >> 1) + i / 4;
                    const float sx = (x + 0.5f) / kImage - 0.5f, sy = 0.5f - (y + 0.5f) / kImage;
                    rays.push_back(Ray::half_line(eye, normalize(forward + sx * right + sy * up)));
                }
    return rays;
}

bool count_traversal(Isa isa) {
    const Scene scene = make_scene(isa);
    const std::vector<Ray> rays = primary_rays();
    std::printf("scene: %zu triangles, %zu rays, ISA %s\n", scene.report().triangles.kept,
                rays.size(), std::string(isa_name(scene.isa())).c_str());
    const auto forms = [&]<bool AnyHit>() {
        const cases::QueryForm<AnyHit> all[] = {{"single", &cases::trace_single<AnyHit>},
                                                {"packet16", &cases::trace_packets<AnyHit, 16>},
                                                {"group16", &cases::trace_groups<AnyHit, 16>},
                                                {"stream", &cases::trace_stream<AnyHit>}};
        for (const cases::QueryForm<AnyHit>& form : all)
            if (const std::size_t bad = cases::count_form(scene, form, rays)) {
                std::fprintf(stderr, "%s: %zu of %zu rays disagree with the single-ray traversal\n",
                             form.name, bad, rays.size());
                return false;
            }
        return true;
    };
    return forms.template operator()<false>() && forms.template operator()<true>();
}

template <int W>
bool count_kernels(Isa isa) {
    static const cases::KernelScene scene = cases::make_kernel_scene();
    const cases::KernelInputs<W> in(scene);
    const KernelTable<W>& table = kernels<W>(isa);
    for (const cases::KernelCase<W>& c : cases::kernel_cases<W>()) {
        cases::KernelOutputs<W> expected(in), got(in);
        c.round(kernels<W>(Isa::scalar), in, expected);
        c.round(table, in, got);
        if (!cases::same_outputs(expected, got)) {
            std::fprintf(stderr, "%s/w%d: outputs differ from the scalar reference\n", c.name, W);
            return false;
        }
        cases::count_case(std::string("kernel/") + c.name, c.tests(in), "test",
                          [&] { c.round(table, in, got); });
    }
    return true;
}

struct Options {
    Isa isa = Isa::scalar;
    int width = 0; // 0: the ISA's
    std::string only;
    bool supported = false;
};

/// The command line; throws std::invalid_argument on anything else.
Options parse(int argc, char** argv) {
    Options o;
    bool have_isa = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        const auto value = [&]() -> std::string_view {
            if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
            return argv[++i];
        };
        if (arg == "--supported") {
            o.supported = true;
        } else if (arg == "--isa") {
            const std::string_view name = value();
            const std::optional<Isa> isa = parse_isa(name);
            if (!isa) throw std::invalid_argument("--isa " + std::string(name) + ": unknown ISA");
            o.isa = *isa;
            have_isa = true;
        } else if (arg == "--width") {
            o.width = std::atoi(std::string(value()).c_str());
        } else if (arg == "--only") {
            o.only = value();
            if (o.only != "kernels" && o.only != "traversal")
                throw std::invalid_argument("--only takes kernels or traversal");
        } else {
            throw std::invalid_argument("unknown argument " + std::string(arg));
        }
    }
    if (!have_isa && !o.supported) throw std::invalid_argument("--isa is required");
    const int native = o.isa == Isa::scalar ? 4 : isa_width(o.isa);
    if (o.width == 0) o.width = native;
    if (o.width != native && o.isa != Isa::scalar)
        throw std::invalid_argument("--width of a SIMD ISA is its own width");
    if (o.width != 4 && o.width != 8 && o.width != 16)
        throw std::invalid_argument("--width takes 4, 8 or 16");
    return o;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        if (o.supported) {
            for (Isa isa : kAllIsas)
                if (isa_supported(isa)) std::printf("%s\n", std::string(isa_name(isa)).c_str());
            return 0;
        }
        if (!isa_supported(o.isa)) {
            std::fprintf(stderr, "kdpack-count-instructions: this machine cannot run %s\n",
                         std::string(isa_name(o.isa)).c_str());
            return 3;
        }
        std::printf("kdpack-count-instructions: ISA %s, kernels at W = %d, callgrind regions %s\n",
                    std::string(isa_name(o.isa)).c_str(), o.width,
                    cases::kCallgrindRegions ? "on" : "off (no valgrind/callgrind.h)");
        bool ok = true;
        if (o.only != "traversal")
            ok = o.width == 4   ? count_kernels<4>(o.isa)
                 : o.width == 8 ? count_kernels<8>(o.isa)
                                : count_kernels<16>(o.isa);
        if (ok && o.only != "kernels") ok = count_traversal(o.isa);
        return ok ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-count-instructions: %s\n", e.what());
        return 1;
    }
}
