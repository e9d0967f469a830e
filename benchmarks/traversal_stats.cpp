// kdpack-traversal-stats: what packet traversal does and costs on real scenes
// (docs/traversal.md). For each scene it traces primary camera rays as single rays and as
// 4-, 8- and 16-wide packets (2x2, 4x2, 4x4 pixel blocks) and as groups of four 16-wide
// packets (8x8 pixel blocks, the group query) and prints
//   - inner steps, leaves, triangle tests and frustum-culled triangles per ray and the average
//     number of active lanes per visited node (the QueryContext's counters);
//   - single-thread Mrays/s (per second of thread CPU time, median of --reps, uncounted) of
//     single rays, packets, groups and the stream API, for primary rays and for one-bounce
//     diffuse rays, whose packets mix direction signs (the sign-coherence measurement), in
//     pixel order and shuffled.
// Results are validated against the single-ray traversal before any time is printed. The
// query forms are benchmarks/cases/traversal_forms.hpp, which kdpack-count-instructions counts
// too.
//
// --count traces the primary rays of each form of the speed table once inside a callgrind
// region instead (benchmarks/cases/callgrind_region.hpp; no timing, no tables): run under
// valgrind --tool=callgrind --collect-atstart=no, it gives instructions per ray of exactly the
// calls the speed table times (benchmarks/vectorization_report.py).
//
//   kdpack-traversal-stats [--size N] [--reps N] [--isa NAME] [--count]
//                          [scene files, shared names or "default"...]
// "default" is the benchmark driver's built-in procedural scene (kdpack_tools/procedural.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "kdpack/kdpack.hpp"
#include "kdpack_tools/camera.hpp"
#include "kdpack_tools/command_line.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/random.hpp"
#include "traversal_forms.hpp"

namespace {

using namespace kdpack;

struct Options {
    int size = 512;
    int reps = 5;
    std::optional<Isa> isa;
    bool count = false;
    std::vector<std::string> scenes;
};

/// The command line; nullopt after --help. Throws std::invalid_argument on a bad
/// option or value.
std::optional<Options> parse(int argc, char** argv) {
    Options o;
    std::string isa;
    cxxopts::Options cli("kdpack-traversal-stats",
                         "Packet traversal counters and single-thread speeds per query form "
                         "(docs/traversal.md).");
    // clang-format off
    cli.add_options()
        ("size", "image side of the primary rays (a multiple of 16)", cxxopts::value(o.size))
        ("reps", "timed repetitions per mode (median)", cxxopts::value(o.reps))
        ("isa", "scalar, sse4, avx2 or avx512 (default: the selected ISA)",
         cxxopts::value(isa))
        ("count", "trace each form once in a callgrind region (no timing, no tables)",
         cxxopts::value(o.count))
        ("scenes", "mesh files, shared scene names or \"default\"", cxxopts::value(o.scenes))
        ("h,help", "print this help");
    // clang-format on
    cli.parse_positional({"scenes"});
    cli.positional_help("[scene files, shared scene names or \"default\"...]");
    if (!tools::parse_command_line(cli, argc, argv)) return std::nullopt;
    if (!isa.empty()) {
        o.isa = parse_isa(isa);
        if (!o.isa) throw std::invalid_argument("--isa '" + isa + "' is not a kdpack ISA");
    }
    if (o.size < 16 || o.size % 16 != 0)
        throw std::invalid_argument("--size must be a positive multiple of 16");
    if (o.reps < 1) throw std::invalid_argument("--reps must be >= 1");
    if (o.scenes.empty()) o.scenes = {"conference.ply.gz", "sponza-dabrovic.ply.gz"};
    return o;
}

/// Primary rays of a size x size image from the tools layer's per-scene view table, grouped
/// as W-ray pixel blocks (W = 1, 4, 8, 16: 1x1, 2x2, 4x2, 4x4) in row-major block order, so
/// consecutive runs of W are packets. W = 64: 8x8 blocks in row-major order, each as its
/// four 4x4 packets in Morton order (runs of 64 are the group queries' groups).
std::vector<Ray> primary_rays(const tools::View& view, int size, int w) {
    const int bw = w == 1 ? 1 : (w == 4 ? 2 : (w == 64 ? 8 : 4)), bh = w / bw;
    const int sub = w == 64 ? 4 : bw; // the packet's block inside a W = 64 group
    const tools::PinholeCamera camera(view, 1.0f);
    const std::size_t n = static_cast<std::size_t>(size);
    std::vector<Ray> rays;
    rays.reserve(n * n);
    for (int by = 0; by < size; by += bh)
        for (int bx = 0; bx < size; bx += bw)
            for (int sy = by; sy < by + bh; sy += sub)
                for (int sx = bx; sx < bx + bw; sx += sub)
                    for (int y = sy; y < sy + std::min(sub, bh); ++y)
                        for (int x = sx; x < sx + sub; ++x)
                            rays.push_back(camera.pixel_ray(x, y, n, n));
    return rays;
}

/// One cosine-distributed bounce from every primary hit (rays that missed are dropped), in
/// the order of the primary rays. Origins are offset along the normal by 1e-4 of the scene.
std::vector<Ray> diffuse_rays(const Scene& scene, const tools::Mesh& mesh,
                              const std::vector<Ray>& primary) {
    tools::Rng rng(7);
    const float eps = 1e-4f * length(scene.bounds().diagonal());
    std::vector<Ray> rays;
    for (Ray ray : primary) {
        Hit hit;
        if (!scene.intersect(ray, hit)) continue;
        const MeshView v = mesh.view();
        const Point3 a = v.corner(hit.prim, 0);
        Vec3 n = normalize(cross(v.corner(hit.prim, 1) - a, v.corner(hit.prim, 2) - a));
        if (dot(n, ray.direction) > 0.0f) n = -n;
        const float u1 = rng.uniform(), u2 = rng.uniform();
        const float r = std::sqrt(u1), phi = 6.2831853f * u2;
        const Vec3 t =
            normalize(std::fabs(n.x) > 0.5f ? cross(n, Vec3{0, 1, 0}) : cross(n, Vec3{1, 0, 0}));
        const Vec3 b = cross(n, t);
        const Vec3 d = r * std::cos(phi) * t + r * std::sin(phi) * b +
                       std::sqrt(std::max(0.0f, 1.0f - u1)) * n;
        rays.push_back(Ray::half_line(ray.at(hit.t) + eps * n, d));
    }
    return rays;
}

/// CPU time of the calling thread: on a shared, loaded machine it does not count the time
/// the thread waits for a core, which wall-clock time would.
double thread_seconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// Median Mrays/s (rays per second of thread CPU time) of `reps` runs of trace(), after checking
/// its results against `reference`.
template <class Trace>
double mrays_per_s(const char* mode, std::size_t rays, int reps,
                   const cases::Results<false>& reference, Trace&& trace) {
    const std::size_t bad = cases::mismatches(trace(), reference);
    if (bad != 0) {
        std::fprintf(stderr, "%s: %zu of %zu rays disagree with the single-ray traversal\n", mode,
                     bad, rays);
        std::exit(1);
    }
    std::vector<double> rates;
    for (int r = 0; r < reps; ++r) {
        const double start = thread_seconds();
        const cases::Results<false> out = trace();
        rates.push_back(rays / (thread_seconds() - start) * 1e-6);
    }
    std::sort(rates.begin(), rates.end());
    return rates[rates.size() / 2];
}

/// Direction octants per packet: fraction of sign-coherent W-packets and mean octants.
template <int W>
void print_octants(const std::vector<Ray>& rays) {
    std::size_t coherent = 0, packets = 0, octants = 0;
    for (std::size_t base = 0; base + W <= rays.size(); base += W, ++packets) {
        unsigned seen = 0;
        for (int i = 0; i < W; ++i) {
            const Vec3 d = rays[base + i].direction;
            seen |= 1u << (std::signbit(d.x) | std::signbit(d.y) << 1 | std::signbit(d.z) << 2);
        }
        octants += std::popcount(seen);
        coherent += std::popcount(seen) == 1;
    }
    std::printf("| %d | %.1f %% | %.2f |\n", W, 100.0 * coherent / packets,
                double(octants) / packets);
}

void print_stats_row(const char* mode, const TraversalStats& s, int w) {
    const double rays = static_cast<double>(s.rays);
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.3f | %.2f (%.0f %%) |\n", mode,
                s.inner_steps / rays, s.leaves / rays, s.triangle_tests / rays,
                s.lane_triangle_tests / rays, s.culled_triangles / rays, s.average_active_lanes(),
                100.0 * s.average_active_lanes() / w);
}

/// The query forms of the speed table (closest hit), each with the order of the primary rays
/// it packs (the W of primary_rays).
struct TableForm {
    cases::QueryForm<false> form;
    int order;
};
constexpr TableForm kTableForms[] = {
    {{"single", &cases::trace_single<false>}, 16},
    {{"packet4", &cases::trace_packets<false, 4>}, 4},
    {{"packet8", &cases::trace_packets<false, 8>}, 8},
    {{"packet16", &cases::trace_packets<false, 16>}, 16},
    {{"group16", &cases::trace_groups<false, 16>}, 64},
    {{"stream", &cases::trace_stream<false>}, 16},
};

/// One row of the speed table: every form on the rays that rays_for(order) gives it.
template <class RaysFor>
void print_speed_row(const char* name, const Scene& scene, int reps, RaysFor&& rays_for) {
    std::printf("| %s |", name);
    for (const TableForm& t : kTableForms) {
        const std::vector<Ray>& rays = rays_for(t.order);
        const double rate =
            mrays_per_s(t.form.name, rays.size(), reps, cases::trace_single<false>(scene, rays),
                        [&] { return t.form.trace(scene, rays, nullptr); });
        std::printf(" %.2f |", rate);
    }
    std::printf("\n");
}

tools::Mesh load_scene(const std::string& arg) {
    if (arg == "default") return tools::default_scene();
    const std::optional<std::filesystem::path> path =
        arg.find('/') == std::string::npos ? tools::shared_scene(arg) : std::filesystem::path(arg);
    if (!path) throw Error(ErrorCode::io, arg + ": not found in KDPACK_SCENES_DIR or ../shared");
    return tools::load_mesh(*path);
}

void run_scene(const std::string& arg, const Options& options) {
    const tools::Mesh mesh = load_scene(arg);
    SceneOptions scene_options;
    scene_options.isa = options.isa;
    // Under valgrind (--count) TBB's workers only add emulation time: valgrind runs one
    // thread at a time.
    if (options.count) scene_options.build.threads = 1;
    const Scene scene(mesh.view(), scene_options);
    const tools::View view = tools::view_for(mesh.name, scene.bounds());
    std::printf("\n## %s (%zu triangles), %dx%d primary rays, ISA %s\n\ncamera: %s\n\n",
                mesh.name.c_str(), mesh.triangle_count(), options.size, options.size,
                std::string(isa_name(scene.isa())).c_str(), tools::describe(view).c_str());
    std::map<int, std::vector<Ray>> primary;
    for (const TableForm& t : kTableForms)
        if (!primary.contains(t.order))
            primary[t.order] = primary_rays(view, options.size, t.order);
    if (options.count) {
        for (const TableForm& t : kTableForms)
            if (const std::size_t bad = cases::count_form(scene, t.form, primary[t.order]))
                throw std::runtime_error(std::string(t.form.name) + ": " + std::to_string(bad) +
                                         " rays disagree with the single-ray traversal");
        return;
    }

    std::printf("| mode | inner steps / ray | leaves / ray | packet-triangle tests / ray "
                "| lane-triangle tests / ray | culled triangles / ray | active lanes per node |\n"
                "|---|---|---|---|---|---|---|\n");
    TraversalStats single, s4, s8, s16, g16;
    cases::trace_single<false>(scene, primary_rays(view, options.size, 1), &single);
    cases::trace_packets<false, 4>(scene, primary[4], &s4);
    cases::trace_packets<false, 8>(scene, primary[8], &s8);
    cases::trace_packets<false, 16>(scene, primary[16], &s16);
    cases::trace_groups<false, 16>(scene, primary[64], &g16);
    print_stats_row("single", single, 1);
    print_stats_row("packet4", s4, 4);
    print_stats_row("packet8", s8, 8);
    print_stats_row("packet16", s16, 16);
    print_stats_row("group16", g16, kGroupRays);

    const std::vector<Ray> diffuse = diffuse_rays(scene, mesh, primary[16]);
    std::vector<Ray> shuffled = diffuse;
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
    std::printf("\nSign coherence of diffuse-ray packets (%zu rays in pixel order):\n\n"
                "| W | sign-coherent packets | octants per packet |\n|---|---|---|\n",
                diffuse.size());
    print_octants<4>(diffuse);
    print_octants<8>(diffuse);
    print_octants<16>(diffuse);

    std::printf("\nSingle-thread Mrays/s (thread CPU time, median of %d):\n\n| rays |",
                options.reps);
    for (const TableForm& t : kTableForms)
        std::printf(" %s |", t.form.name);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < std::size(kTableForms); ++i)
        std::printf("---|");
    std::printf("\n");
    print_speed_row("primary", scene, options.reps,
                    [&](int order) -> const std::vector<Ray>& { return primary[order]; });
    print_speed_row("diffuse, pixel order", scene, options.reps,
                    [&](int) -> const std::vector<Ray>& { return diffuse; });
    print_speed_row("diffuse, shuffled", scene, options.reps,
                    [&](int) -> const std::vector<Ray>& { return shuffled; });
}

} // namespace

int main(int argc, char** argv) {
    try {
        const std::optional<Options> options = parse(argc, argv);
        if (!options) return 0;
        std::printf("# kdpack-traversal-stats: selected ISA %s\n",
                    std::string(isa_name(options->isa.value_or(selected_isa()))).c_str());
        for (const std::string& scene : options->scenes)
            run_scene(scene, *options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-traversal-stats: %s (--help lists the options)\n", e.what());
        return 2;
    }
    return 0;
}
