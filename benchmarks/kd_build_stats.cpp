// kdpack-build-stats: builds the kd-tree of meshes and prints the build report as a Markdown
// table (the table in docs/kdtree.md), optionally with single-ray trace speed, so that cost
// constants can be compared by measurement. With --scaling it builds growing procedural
// scenes and prints time / (N log2 N), which stays flat for an O(N log N) build. With
// --save FILE it also saves the built tree, and with --load FILE it loads a saved tree of the
// mesh (Scene::load) and prints the load time next to the build time (no build when --load is
// given without --save: what a profiler of the load alone wants).
//
//   kdpack-build-stats [--kt X] [--ki X] [--bonus X] [--max-depth N] [--max-refs R]
//                      [--threads N] [--rays N] [--scaling MAX | --soup N] [--shared]
//                      [--watertight] [--save FILE] [--load FILE]
//                      [mesh files...]        (--help: the options; a bad value is an error)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <sys/resource.h>
#include <vector>

#include <cxxopts.hpp>

#include "kdpack/scene.hpp"
#include "kdpack_tools/command_line.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/random.hpp"

namespace {

using namespace kdpack;

struct Options {
    KdBuildOptions build;
    bool watertight = false;
    std::string save; ///< --save FILE: save the built tree there
    std::string load; ///< --load FILE: load the saved tree of the mesh from there
    std::size_t rays = 0;
    std::size_t scaling_max = 0;
    bool scaling_only_max = false; ///< --soup N: just the N-triangle soup
    std::vector<std::string> meshes;
};

/// The command line; nullopt after --help. Throws std::invalid_argument on a bad
/// option or value; the build options' ranges are checked by the build itself.
std::optional<Options> parse(int argc, char** argv) {
    Options o;
    std::size_t soup = 0;
    bool shared = false;
    cxxopts::Options cli("kdpack-build-stats",
                         "Builds the kd-tree of meshes and prints the build report as a Markdown "
                         "table (docs/kdtree.md), optionally with single-ray trace counters.");
    // clang-format off
    cli.add_options()
        ("kt", "K_T, the traversal cost", cxxopts::value(o.build.traversal_cost))
        ("ki", "K_I, the intersection cost", cxxopts::value(o.build.intersection_cost))
        ("bonus", "the empty-space bonus lambda", cxxopts::value(o.build.empty_bonus))
        ("max-depth", "depth limit (0 = automatic)", cxxopts::value(o.build.max_depth))
        ("max-refs", "reference budget per triangle",
         cxxopts::value(o.build.max_references_per_triangle))
        ("threads", "build threads (0 = all)", cxxopts::value(o.build.threads))
        ("rays", "trace N primary and N random rays per mesh", cxxopts::value(o.rays))
        ("scaling", "build random soups of 1000, 4000, ... up to N triangles",
         cxxopts::value(o.scaling_max))
        ("soup", "build only the N-triangle soup of --scaling", cxxopts::value(soup))
        ("shared", "add the shared scenes (../shared/scenes/ply)", cxxopts::value(shared))
        ("watertight", "build (and load) watertight scenes", cxxopts::value(o.watertight))
        ("save", "save the built tree of the (one) mesh to FILE", cxxopts::value(o.save))
        ("load", "load the saved tree of the (one) mesh from FILE and print the load time; "
                 "without --save, no build", cxxopts::value(o.load))
        ("meshes", "mesh files", cxxopts::value(o.meshes))
        ("h,help", "print this help");
    // clang-format on
    cli.parse_positional({"meshes"});
    cli.positional_help("[mesh files...]");
    if (!tools::parse_command_line(cli, argc, argv)) return std::nullopt;
    if (soup > 0) {
        o.scaling_max = soup;
        o.scaling_only_max = true;
    }
    if (shared) {
        for (const char* name : {"cornell_box", "teapot", "dragon_res3", "sponza-dabrovic", "bunny",
                                 "sibenik", "dragon_res2", "conference", "dragon"}) {
            const auto path = tools::shared_scene(std::string(name) + ".ply.gz");
            if (path)
                o.meshes.push_back(path->string());
            else
                std::fprintf(stderr, "skipping %s: not found\n", name);
        }
    }
    if (o.meshes.empty() && o.scaling_max == 0)
        throw std::invalid_argument("no meshes given (and no --scaling or --soup)");
    if ((!o.save.empty() || !o.load.empty()) && (o.meshes.size() != 1 || o.scaling_max > 0))
        throw std::invalid_argument("--save and --load take exactly one mesh file");
    return o;
}

SceneOptions scene_options(const Options& o) {
    SceneOptions options;
    options.build = o.build;
    options.watertight = o.watertight;
    return options;
}

/// CPU time of the calling thread: on a machine shared with other jobs it measures the work
/// done, where wall time would also count the time spent descheduled.
double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the whole process (all threads).
double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Primary rays of a pinhole camera outside the scene looking at its centre, and rays from
/// random points inside the box in random directions (secondary-ray-like).
std::vector<Ray> make_rays(const Box3& box, std::size_t count) {
    std::vector<Ray> rays;
    rays.reserve(2 * count);
    const Vec3 diag = box.diagonal();
    const Point3 centre = box.center();
    const Vec3 back = normalize(Vec3{0.55f, 0.35f, 0.75f});
    const Point3 eye = centre + back * (1.1f * length(diag));
    const Vec3 forward = -back;
    const Vec3 right = normalize(cross(forward, Vec3{0, 1, 0}));
    const Vec3 up = cross(right, forward);
    const auto side = static_cast<std::size_t>(std::sqrt(static_cast<double>(count)));
    for (std::size_t y = 0; y < side; ++y)
        for (std::size_t x = 0; x < side; ++x) {
            const float u = (x + 0.5f) / side * 2.0f - 1.0f, v = (y + 0.5f) / side * 2.0f - 1.0f;
            rays.push_back(Ray::half_line(eye, forward + right * (0.6f * u) + up * (0.6f * v)));
        }
    tools::Rng rng(12345);
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 o =
            box.lo + Vec3{diag.x * rng.uniform(), diag.y * rng.uniform(), diag.z * rng.uniform()};
        Vec3 d;
        do
            d = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        while (length_squared(d) > 1.0f || length_squared(d) < 1e-4f);
        rays.push_back(Ray::half_line(o, d));
    }
    return rays;
}

struct TraceResult {
    double mrays_per_cpu_second = 0.0;
    double hit_fraction = 0.0;
    TraversalStats stats; ///< totals over the rays
};

/// Single-ray closest-hit throughput on one thread in Mrays per CPU second (best of three
/// uncounted passes), the hit fraction and the work counters (one more, counted pass).
TraceResult trace(const Scene& scene, const std::vector<Ray>& rays) {
    TraceResult result;
    double best = 1e30;
    std::size_t hits = 0;
    for (int pass = 0; pass < 3; ++pass) {
        hits = 0;
        const double start = thread_cpu_seconds();
        for (Ray ray : rays) {
            Hit hit;
            hits += scene.intersect(ray, hit);
        }
        best = std::min(best, thread_cpu_seconds() - start);
    }
    for (Ray ray : rays) {
        Hit hit;
        scene.intersect(ray, hit, {.stats = &result.stats});
    }
    result.mrays_per_cpu_second = static_cast<double>(rays.size()) / best * 1e-6;
    result.hit_fraction = static_cast<double>(hits) / static_cast<double>(rays.size());
    return result;
}

void print_header(bool with_rays) {
    std::printf("| scene | triangles | build s (wall) | build s (CPU) | nodes | leaves (empty) | "
                "depth max/avg | refs/tri | tris/leaf | SAH cost | MB | bytes/tri |%s\n",
                with_rays ? " Mrays/CPU-s | hit % | steps/ray | leaves/ray | tests/ray |" : "");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|%s\n",
                with_rays ? "---:|---:|---:|---:|---:|" : "");
}

void print_row(const std::string& name, const Scene& scene, double build_cpu_seconds,
               const std::vector<Ray>* rays) {
    const KdBuildReport& r = scene.report();
    std::printf("| %s | %zu | %.2f | %.2f | %zu | %zu (%zu) | %d/%.1f | %.2f | %.2f | %.1f | "
                "%.1f | %.0f |",
                name.c_str(), r.triangles.kept, r.build_seconds, build_cpu_seconds, r.nodes,
                r.leaves, r.empty_leaves, r.max_depth, r.avg_leaf_depth, r.references_per_triangle,
                r.triangles_per_leaf, r.sah_cost, static_cast<double>(r.bytes) / 1048576.0,
                r.bytes_per_triangle);
    if (rays) {
        const TraceResult t = trace(scene, *rays);
        const double n = static_cast<double>(rays->size());
        std::printf(" %.2f | %.0f |", t.mrays_per_cpu_second, 100.0 * t.hit_fraction);
        std::printf(" %.1f | %.1f | %.1f |", static_cast<double>(t.stats.inner_steps) / n,
                    static_cast<double>(t.stats.leaves) / n,
                    static_cast<double>(t.stats.triangle_tests) / n);
    }
    std::printf("\n");
    std::fflush(stdout);
}

/// Random soup of n triangles sized to the mean spacing, so that density and overlap stay
/// the same at every n.
tools::Mesh scaling_soup(std::size_t n) {
    tools::Mesh mesh;
    mesh.name = "soup";
    tools::Rng rng(n);
    const float spacing = std::cbrt(1.0f / static_cast<float>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const Point3 c{rng.uniform(), rng.uniform(), rng.uniform()};
        for (int corner = 0; corner < 3; ++corner) {
            const Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
            const Point3 p = c + d * spacing;
            mesh.positions.insert(mesh.positions.end(), {p.x, p.y, p.z});
            mesh.indices.push_back(static_cast<std::uint32_t>(3 * i + corner));
        }
    }
    return mesh;
}

void run_scaling(const Options& o) {
    std::printf("| triangles | build s (wall) | build s (CPU) | CPU ns per N log2 N | refs/tri | "
                "nodes |\n|---:|---:|---:|---:|---:|---:|\n");
    std::vector<std::size_t> sizes;
    for (std::size_t n = 1000; n < o.scaling_max && !o.scaling_only_max; n *= 4)
        sizes.push_back(n);
    sizes.push_back(o.scaling_max);
    for (const std::size_t n : sizes) {
        const tools::Mesh mesh = scaling_soup(n);
        const double cpu_start = process_cpu_seconds();
        const Scene scene(mesh.view(), scene_options(o));
        const double cpu = process_cpu_seconds() - cpu_start;
        const KdBuildReport& r = scene.report();
        const double nlogn = static_cast<double>(n) * std::log2(static_cast<double>(n));
        std::printf("| %zu | %.3f | %.3f | %.1f | %.2f | %zu |\n", n, r.build_seconds, cpu,
                    cpu / nlogn * 1e9, r.references_per_triangle, r.nodes);
        std::fflush(stdout);
        if (o.scaling_only_max && o.rays > 0) { // --soup N --rays M: also trace it
            const std::vector<Ray> rays = make_rays(scene.bounds(), o.rays);
            std::printf("\n");
            print_header(true);
            print_row(mesh.name, scene, cpu, &rays);
        }
    }
}

double wall_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

/// One mesh: built (unless only --load is given), saved (--save), loaded (--load).
void run_mesh(const Options& o, const std::string& path) {
    const tools::Mesh mesh = tools::load_mesh(path);
    const bool build = o.load.empty() || !o.save.empty();
    double build_wall = 0.0, build_cpu = 0.0;
    if (build) {
        const double cpu_start = process_cpu_seconds();
        const Scene scene(mesh.view(), scene_options(o));
        build_cpu = process_cpu_seconds() - cpu_start;
        build_wall = scene.report().build_seconds;
        const std::vector<Ray> rays =
            o.rays > 0 ? make_rays(scene.bounds(), o.rays) : std::vector<Ray>{};
        print_row(mesh.name, scene, build_cpu, o.rays > 0 ? &rays : nullptr);
        if (!o.save.empty()) {
            const double start = wall_seconds();
            scene.save(o.save);
            std::printf("\nsaved %s (%.1f MiB) in %.3f s wall\n", o.save.c_str(),
                        static_cast<double>(std::filesystem::file_size(o.save)) / 1048576.0,
                        wall_seconds() - start);
        }
    }
    if (o.load.empty()) return;
    const double wall_start = wall_seconds(), cpu_start = process_cpu_seconds();
    const Scene loaded = Scene::load(o.load, mesh.view(), scene_options(o));
    const double load_cpu = process_cpu_seconds() - cpu_start;
    const double load_wall = wall_seconds() - wall_start;
    if (!build) {
        const std::vector<Ray> rays =
            o.rays > 0 ? make_rays(loaded.bounds(), o.rays) : std::vector<Ray>{};
        // Build columns 0: a loaded scene was not built; its times are on the line below.
        print_row(mesh.name + " (loaded)", loaded, 0.0, o.rays > 0 ? &rays : nullptr);
    }
    std::printf("\nloaded %s: %.3f s wall, %.3f s CPU", o.load.c_str(), load_wall, load_cpu);
    if (build)
        std::printf(" = %.1f %% of the build's wall time, %.1f %% of its CPU time",
                    100.0 * load_wall / build_wall, 100.0 * load_cpu / build_cpu);
    std::printf("\n");
}

/// Peak memory of the whole run (meshes, rays and trees included): docs/robustness.md.
void print_peak_rss() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("\npeak RSS: %.1f MiB\n", static_cast<double>(usage.ru_maxrss) / 1024.0);
}

} // namespace

int main(int argc, char** argv) {
    try {
        const std::optional<Options> parsed = parse(argc, argv);
        if (!parsed) return 0;
        const Options& o = *parsed;
        std::printf("K_T = %g, K_I = %g, empty bonus = %g, max depth = %d (0 = auto), "
                    "threads = %d (0 = all)\n\n",
                    o.build.traversal_cost, o.build.intersection_cost, o.build.empty_bonus,
                    o.build.max_depth, o.build.threads);
        if (o.scaling_max > 0) run_scaling(o);
        if (!o.meshes.empty()) {
            print_header(o.rays > 0);
            for (const std::string& path : o.meshes)
                run_mesh(o, path);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-build-stats: %s (--help lists the options)\n", e.what());
        return 2;
    }
    print_peak_rss();
    return 0;
}
