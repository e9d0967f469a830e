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

namespace {

/// What every mode of one workload is run with, and where its numbers go.
struct WorkloadRun {
    const Workload& workload;
    const TraceResults& reference;
    const BenchSettings& settings;
    const tools::Progress& progress;
    WorkloadAgreement& agreement;
    RunReport& report;
};

/// Validates `mode` against the reference (its warm-up), then times it.
void bench_mode(const TraceMode& mode, const WorkloadRun& run) {
    const Workload& workload = run.workload;
    const std::size_t n = workload.rays.size();
    const int threads = run.settings.options.threads;
    const auto tile = static_cast<std::size_t>(run.settings.options.tile);
    const std::string label = mode.engine + "/" + mode.mode;
    run.progress.step(workload.name + ": " + label + " (" + std::to_string(n) + " rays)");
    TraceResults results(n);
    run_mode(mode, workload.rays, results, threads, tile);
    const Agreement a = compare(workload.rays, run.reference, results, workload.closest_hit,
                                run.settings.tolerance);
    run.agreement.by_mode.emplace_back(label, a);
    if (mode.engine == "kdpack") run.agreement.worst.merge_worst(a);

    const std::vector<double> seconds = time_repetitions(run.settings.options.reps, [&] {
        run_mode(mode, workload.rays, results, threads, tile, RunKind::timed);
    });
    run.report.results.push_back({workload.name, mode.engine, mode.mode, n,
                                  summarize(mrays_per_second(seconds, n)), mode.kernel});
}

/// The W-wide kernel modes of both engines on one set of packets prepared from the workload's
/// rays (freed before the next width's, to hold one width's copy at a time).
template <int W>
void bench_kernel_modes(const Scene& kdpack, const EmbreeEngine& embree, const WorkloadRun& run) {
    const Workload& workload = run.workload;
    run.progress.step(workload.name + ": preparing " + std::to_string(W) + "-wide packets");
    const PreparedPackets<W> prepared(workload.rays);
    std::vector<TraceMode> modes = kdpack_kernel_modes<W>(kdpack, workload.closest_hit, prepared);
    modes.push_back(embree_kernel_mode<W>(embree.fast_high(), workload.closest_hit,
                                          workload.coherent, prepared));
    for (const TraceMode& mode : modes)
        bench_mode(mode, run);
}

} // namespace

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

    WorkloadAgreement agreement;
    agreement.workload = workload.name;
    agreement.reference = kReferenceName;
    agreement.worst.rays = workload.rays.size();
    const WorkloadRun run{workload, reference, settings, progress, agreement, report};
    for (const TraceMode& mode : modes)
        bench_mode(mode, run);
    bench_kernel_modes<4>(kdpack, embree, run);
    bench_kernel_modes<8>(kdpack, embree, run);
    bench_kernel_modes<16>(kdpack, embree, run);
    report.agreement.push_back(std::move(agreement));
}

} // namespace kdpack::bench
