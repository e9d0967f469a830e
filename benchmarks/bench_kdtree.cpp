// kdpack-bench-kdtree: Google Benchmark micro-benchmarks of the kd-tree.
//
//   BM_Build/terrain_<triangles>/threads:<n>  SAH kd-tree build (the Scene constructor) of
//   procedural
//       terrains of 8k to 524k triangles with 1 and 2 build threads (items = triangles).
//   BM_Trace/<ray class>/<mode>/kt:<K_T>  one thread tracing 256 x 256 primary rays and the
//       shadow, ao and diffuse rays made from their hits (kdpack-bench's workloads) through
//       Scene's single-ray, 16-wide packet and stream queries (items = rays), on trees built
//       with traversal cost K_T = 15 (Wald & Havran's) and 30 (the default), so that one
//       run compares the cost constants on the same rays. The scene is conference.ply.gz when the
//       shared meshes are there, the built-in default scene otherwise (printed in the context as
//       "trace_scene").
//
// Validate before timing (../shared/STYLE.md, practice 11): every build benchmark first checks 256
// random rays of its tree against brute force over all triangles, and every trace benchmark
// first compares all its rays with Embree's watertight single-ray answers (kdpack-bench's
// agreement rule, at most 0.01 % mismatching rays); a failure stops the benchmark with
// SkipWithError ("ERROR OCCURRED" in the output). --benchmark_format=json works as usual.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agreement.hpp"
#include "embree_build.hpp"
#include "embree_modes.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/triangle.hpp"
#include "kdpack_modes.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/procedural.hpp"
#include "kdpack_tools/progress.hpp"
#include "kdpack_tools/random.hpp"
#include "scene_setup.hpp"
#include "workload_bench.hpp"
#include "workloads.hpp"

namespace kdpack::bench {
namespace {

/// Closest hit over all triangles with the scalar reference test (nullopt: miss).
std::optional<float> brute_force(const MeshView& mesh, const Ray& ray) {
    std::optional<float> best;
    Ray r = ray;
    for (std::size_t i = 0; i < mesh.triangle_count(); ++i) {
        const auto hit =
            intersect(Triangle{mesh.corner(i, 0), mesh.corner(i, 1), mesh.corner(i, 2)}, r);
        if (hit) {
            best = hit->t;
            r.tmax = hit->t;
        }
    }
    return best;
}

/// Whether `scene` answers 256 random rays through the mesh's bounds as brute force does.
bool tree_agrees(const Scene& scene, const tools::Mesh& mesh, std::string& why) {
    const Box3 box = mesh.bounds();
    tools::Rng rng(42);
    for (int i = 0; i < 256; ++i) {
        const Point3 from = {rng.uniform(box.lo.x, box.hi.x), box.hi.y + 1.0f,
                             rng.uniform(box.lo.z, box.hi.z)};
        const Point3 to = {rng.uniform(box.lo.x, box.hi.x), box.lo.y - 1.0f,
                           rng.uniform(box.lo.z, box.hi.z)};
        Ray ray = Ray::half_line(from, normalize(to - from));
        const std::optional<float> expected = brute_force(mesh.view(), ray);
        Hit hit;
        const bool found = scene.intersect(ray, hit);
        if (found != expected.has_value() ||
            (found && std::fabs(hit.t - *expected) > 1e-4f * *expected)) {
            why = "ray " + std::to_string(i) + " disagrees with brute force";
            return false;
        }
    }
    return true;
}

void BM_Build(benchmark::State& state, std::size_t resolution) {
    const tools::Mesh mesh = tools::make_terrain(resolution);
    SceneOptions options;
    options.build.threads = static_cast<int>(state.range(0));
    std::string why;
    if (!tree_agrees(Scene(mesh.view(), options), mesh, why)) {
        state.SkipWithError(why.c_str());
        return;
    }
    for (auto _ : state) {
        const Scene scene(mesh.view(), options);
        benchmark::DoNotOptimize(scene.report().nodes);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.triangle_count()));
    state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
}

/// K_T values the trace benchmarks build trees with: Wald & Havran's 15 and the default 30
/// (KdBuildOptions::traversal_cost), named explicitly so the comparison survives a new default.
constexpr float kTraversalCosts[] = {15.0f, 30.0f};

/// The trace benchmarks' scene, engines and workloads, made once on first use.
struct TraceFixture {
    BenchScene scene;
    std::unique_ptr<Scene> kdpack[std::size(kTraversalCosts)];
    EmbreeEngine embree;
    std::vector<Workload> workloads;
    std::vector<TraceResults> references;

    TraceFixture() {
        Options options;
        options.width = options.height = 256;
        if (const auto path = tools::shared_scene("conference.ply.gz"))
            options.scenes = {path->string()};
        const tools::Progress silent(false);
        scene = setup_scene(options, silent);
        const std::vector<SceneGeometry> geometries = scene.geometries();
        for (std::size_t i = 0; i < std::size(kTraversalCosts); ++i) {
            SceneOptions scene_options;
            scene_options.build.threads = 2;
            scene_options.build.traversal_cost = kTraversalCosts[i];
            kdpack[i] = std::make_unique<Scene>(geometries, scene_options);
        }
        embree.build_all(geometries, 1, silent);
        const PrimaryWorkload primary = primary_workload(scene, options);
        const std::vector<Hit> primary_hits =
            trace_reference_hits(embree, primary.workload.rays, 2, 256);
        workloads.push_back(primary.workload);
        references.push_back(TraceResults::from_hits(primary_hits));
        for (const char* name : {"shadow", "ao", "diffuse"}) {
            workloads.push_back(secondary_workload(name, scene, primary, primary_hits));
            references.push_back(reference(workloads.back()));
        }
    }
    TraceResults reference(const Workload& w) const {
        TraceResults r(w.rays.size());
        run_mode(embree_single_mode(embree.robust_high(), w.closest_hit), w.rays, r, 2, 256);
        return r;
    }
    static TraceFixture& get() {
        static TraceFixture fixture;
        return fixture;
    }
};

void BM_Trace(benchmark::State& state, std::size_t workload, std::size_t mode, std::size_t kt) {
    TraceFixture& f = TraceFixture::get();
    const Workload& w = f.workloads[workload];
    const TraceMode m = kdpack_modes(*f.kdpack[kt], w.closest_hit)[mode];
    TraceResults results(w.rays.size());
    run_mode(m, w.rays, results, 1, 256);
    const Agreement a = compare(w.rays, f.references[workload], results, w.closest_hit,
                                Tolerance{1e-4, 1e-6 * f.scene.diagonal});
    if (!a.passes()) {
        state.SkipWithError("kdpack disagrees with Embree on more than 0.01 % of the rays");
        return;
    }
    for (auto _ : state)
        run_mode(m, w.rays, results, 1, 256);
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.rays.size()));
    state.counters["rays"] = static_cast<double>(w.rays.size());
    state.counters["hit_mismatch"] = static_cast<double>(a.hit_mismatch);
}

} // namespace
} // namespace kdpack::bench

int main(int argc, char** argv) {
    using namespace kdpack::bench;
    for (std::size_t resolution : {64, 128, 256, 512}) {
        const std::string name = "BM_Build/terrain_" + std::to_string(2 * resolution * resolution);
        benchmark::RegisterBenchmark(name.c_str(), BM_Build, resolution)
            ->Arg(1)
            ->Arg(2)
            ->ArgName("threads")
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    const char* workloads[] = {"primary", "shadow", "ao", "diffuse"};
    const char* modes[] = {"single", "packet4", "packet8", "packet16", "stream"};
    for (std::size_t w = 0; w < 4; ++w)
        for (std::size_t m : {0u, 3u, 4u})
            for (std::size_t kt = 0; kt < std::size(kTraversalCosts); ++kt) {
                const std::string name =
                    std::string("BM_Trace/") + workloads[w] + "/" + modes[m] +
                    "/kt:" + std::to_string(static_cast<int>(kTraversalCosts[kt]));
                benchmark::RegisterBenchmark(name.c_str(), BM_Trace, w, m, kt)
                    ->Unit(benchmark::kMillisecond);
            }
    const auto scene = kdpack::tools::shared_scene("conference.ply.gz");
    benchmark::AddCustomContext("trace_scene", scene ? "conference" : "default (procedural)");
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
