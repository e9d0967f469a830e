// kdpack-bench: ray throughput of kdpack against Embree 3 on the same rays.
//
// Loads a scene of one or several mesh files (or makes the built-in procedural one), builds
// both engines on the same geometries in the same geom_id order, generates every
// workload's rays once, and for each workload and engine/mode: traces all rays once and
// compares the answers with Embree's watertight single-ray reference, then times the mode
// (that first run is its warm-up). Tables go to stdout only after every workload has been
// validated; progress goes to stderr. Exit status: 0 agreement passed, 1 agreement FAILED,
// 2 error. docs/benchmarks.md describes the method and the results.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>

#include "embree_build.hpp"
#include "kdpack_build.hpp"
#include "kdpack_tools/progress.hpp"
#include "machine_info.hpp"
#include "options.hpp"
#include "preview_png.hpp"
#include "report.hpp"
#include "scene_setup.hpp"
#include "workload_bench.hpp"
#include "workloads.hpp"

namespace kdpack::bench {

namespace {

int run(const Options& options, const std::string& command) {
    const tools::Progress progress(!options.quiet);
    RunReport report;
    report.command = command;
    report.machine = cpu_model();
    report.date = utc_now();
    report.load_average = load_average();
    report.threads = options.threads;
    report.width = options.width;
    report.height = options.height;

    const BenchScene scene = setup_scene(options, progress);
    report.scene = scene.name;
    report.triangles = scene.triangle_count();
    for (std::size_t g = 0; g < scene.meshes.size(); ++g)
        report.geometries.push_back({scene.paths[g], scene.meshes[g].triangle_count(), 0});
    report.diagonal = scene.diagonal;
    report.view = scene.view_text;

    const std::vector<SceneGeometry> geometries = scene.geometries();
    const KdpackEngine kdpack =
        build_kdpack(geometries, options.threads, options.build_reps, progress);
    EmbreeEngine embree;
    embree.build_all(geometries, options.build_reps, progress);
    report.isa = std::string(isa_name(kdpack.scene->isa()));
    report.builds = kdpack.builds;
    report.kdpack_build = kdpack.traced;
    report.builds.insert(report.builds.end(), embree.builds.begin(), embree.builds.end());
    report.embree_build = kdpack.builds.size() + embree.traced;

    const BenchSettings settings{options, Tolerance{1e-4, 1e-6 * scene.diagonal}, 1e-4};
    report.tolerance_relative = settings.tolerance.relative;
    report.tolerance_absolute = settings.tolerance.absolute;
    report.mismatch_limit = settings.mismatch_limit;

    // Secondary rays start at the reference's primary hits, so primary rays are always traced.
    progress.step("primary rays: generating and tracing the reference");
    const PrimaryWorkload primary = primary_workload(scene, options);
    const std::vector<Hit> primary_full_hits = trace_reference_hits(
        embree, primary.workload.rays, options.threads, static_cast<std::size_t>(options.tile));
    const TraceResults primary_hits = TraceResults::from_hits(primary_full_hits);
    for (const Hit& hit : primary_full_hits)
        if (hit.valid()) ++report.geometries.at(hit.geom).primary_hits;
    if (!options.png.empty()) {
        write_preview_png(options.png, options.width, options.height, primary, primary_hits,
                          geometries);
        progress.step("wrote " + options.png);
    }
    for (const std::string& name : options.workloads) {
        const Workload workload = name == "primary"
                                      ? primary.workload
                                      : secondary_workload(name, scene, primary, primary_full_hits);
        const TraceResults reference =
            name == "primary" ? primary_hits : trace_reference(embree, workload, settings);
        bench_workload(workload, reference, *kdpack.scene, *kdpack.watertight, embree, settings,
                       progress, report);
    }

    print_tables(std::cout, report);
    if (!options.json.empty()) {
        std::ofstream out(options.json);
        write_json(out, report);
        if (!out) throw std::runtime_error("cannot write " + options.json);
        progress.step("wrote " + options.json);
    }
    return report.passed() ? 0 : 1;
}

} // namespace

} // namespace kdpack::bench

int main(int argc, char** argv) {
    try {
        const auto options = kdpack::bench::parse_options(argc, argv);
        if (!options) return 0;
        return kdpack::bench::run(*options, kdpack::bench::command_line(argc, argv));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-bench: error: %s\n", e.what());
        return 2;
    }
}
