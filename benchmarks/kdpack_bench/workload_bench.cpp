#include "workload_bench.hpp"

#include "embree_modes.hpp"
#include "kdpack_modes.hpp"
#include "kdpack_tools/fp_mode.hpp"
#include "kdpack_tools/parallel.hpp"
#include "timing.hpp"

namespace kdpack::bench {

TraceResults trace_reference(const EmbreeEngine& embree, const Workload& workload,
                             const BenchSettings& settings) {
    TraceResults results(workload.rays.size());
    run_mode(embree_single_mode(embree.robust_high(), workload.closest_hit), workload.rays, results,
             settings.options.threads, static_cast<std::size_t>(settings.options.tile));
    return results;
}

std::vector<Hit> trace_reference_hits(const EmbreeEngine& embree, std::span<const Ray> rays,
                                      int threads, std::size_t tile) {
    std::vector<Hit> hits(rays.size());
    const tools::EmbreeScene& reference = embree.robust_high();
    tools::parallel_for_tiles(rays.size(), tile, threads, [&](std::size_t begin, std::size_t end) {
        tools::enable_ftz_daz();
        for (std::size_t i = begin; i < end; ++i) {
            Ray ray = rays[i];
            reference.intersect1(ray, hits[i]);
        }
    });
    return hits;
}

void bench_workload(const Workload& workload, const TraceResults& reference, const Scene& kdpack,
                    const Scene& kdpack_watertight, const EmbreeEngine& embree,
                    const BenchSettings& settings, const tools::Progress& progress,
                    RunReport& report) {
    const bool closest = workload.closest_hit;
    std::vector<TraceMode> modes = kdpack_modes(kdpack, closest);
    for (TraceMode& m : kdpack_watertight_modes(kdpack_watertight, closest))
        modes.push_back(std::move(m));
    for (TraceMode& m : embree_modes(embree.fast_high(), closest, workload.coherent))
        modes.push_back(std::move(m));
    modes.push_back(
        embree_packet16_mode(embree.fast_medium(), closest, workload.coherent, " MEDIUM"));
    modes.push_back(
        embree_packet16_mode(embree.robust_high(), closest, workload.coherent, " ROBUST"));

    const std::size_t n = workload.rays.size();
    const int threads = settings.options.threads;
    const auto tile = static_cast<std::size_t>(settings.options.tile);
    WorkloadAgreement agreement;
    agreement.workload = workload.name;
    agreement.reference = kReferenceName;
    agreement.worst.rays = n;
    for (const TraceMode& mode : modes) {
        const std::string label = mode.engine + "/" + mode.mode;
        progress.step(workload.name + ": " + label + " (" + std::to_string(n) + " rays)");
        TraceResults results(n);
        run_mode(mode, workload.rays, results, threads, tile);
        const Agreement a = compare(workload.rays, reference, results, closest, settings.tolerance);
        agreement.by_mode.emplace_back(label, a);
        if (mode.engine == "kdpack") agreement.worst.merge_worst(a);

        const std::vector<double> seconds = time_repetitions(
            settings.options.reps, [&] { run_mode(mode, workload.rays, results, threads, tile); });
        report.results.push_back(
            {workload.name, mode.engine, mode.mode, n, summarize(mrays_per_second(seconds, n))});
    }
    report.agreement.push_back(std::move(agreement));
}

} // namespace kdpack::bench
