#include "report.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "json_writer.hpp"

namespace kdpack::bench {

namespace {

/// printf into a stream (the tables are column-aligned text).
void print(std::ostream& out, const char* format, ...) {
    char line[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(line, sizeof line, format, args);
    va_end(args);
    out << line;
}

/// Embree's fastest median on `m`'s workload among the timings of m's kind (whole calls or
/// kernels); 0 when there is none.
double best_embree(const RunReport& report, const ModeTiming& m) {
    double best = 0.0;
    for (const ModeTiming& e : report.results)
        if (e.workload == m.workload && e.engine == "embree" && e.kernel == m.kernel)
            best = std::max(best, e.mrays_per_s.median);
    return best;
}

/// Median of Embree's single-ray query (rtcIntersect1 or rtcOccluded1) on `workload`.
double embree_single(const RunReport& report, const std::string& workload) {
    for (const ModeTiming& m : report.results)
        if (m.workload == workload && m.engine == "embree" &&
            (m.mode == "rtcIntersect1" || m.mode == "rtcOccluded1"))
            return m.mrays_per_s.median;
    return 0.0;
}

double ratio(double a, double b) {
    return b > 0.0 ? a / b : 0.0;
}

double bytes_per_triangle(const RunReport& report, std::size_t bytes) {
    return report.triangles > 0 ? static_cast<double>(bytes) / static_cast<double>(report.triangles)
                                : 0.0;
}

void write_agreement(JsonWriter& json, const Agreement& a) {
    json.begin_object();
    json.member("rays", static_cast<std::uint64_t>(a.rays));
    json.member("hit_mismatch", static_cast<std::uint64_t>(a.hit_mismatch));
    json.member("prim_mismatch", static_cast<std::uint64_t>(a.prim_mismatch));
    json.member("prim_ties", static_cast<std::uint64_t>(a.prim_ties));
    json.member("geom_mismatch", static_cast<std::uint64_t>(a.geom_mismatch));
    json.member("max_rel_t_err", a.max_rel_t_err);
    json.member("max_ng_err", a.max_ng_err);
    json.member("mismatch_fraction", a.mismatch_fraction());
    json.key("examples");
    json.begin_array();
    for (std::size_t i : a.examples)
        json.value(static_cast<std::uint64_t>(i));
    json.end_array();
}

void write_summary(JsonWriter& json, std::string_view name, const Summary& s) {
    json.key(name);
    json.begin_object();
    json.member("median", s.median);
    json.member("min", s.min);
    json.member("max", s.max);
    json.end_object();
}

} // namespace

bool RunReport::passed() const {
    return std::all_of(agreement.begin(), agreement.end(),
                       [&](const WorkloadAgreement& w) { return w.worst.passes(mismatch_limit); });
}

void print_tables(std::ostream& out, const RunReport& r) {
    print(out, "kdpack-bench  %s\n", r.command.c_str());
    print(out, "scene %s: %zu triangles, diagonal %.4g; view %s; %dx%d\n", r.scene.c_str(),
          r.triangles, r.diagonal, r.view.c_str(), r.width, r.height);
    for (std::size_t g = 0; g < r.geometries.size(); ++g) {
        const GeometryInfo& info = r.geometries[g];
        print(out, "  geom_id %zu: %s, %zu triangles, %zu primary hits\n", g,
              info.path.empty() ? "(built-in)" : info.path.c_str(), info.triangles,
              info.primary_hits);
    }
    print(out, "machine %s, %d tracing threads, kdpack ISA %s, %s, load average %.2f\n\n",
          r.machine.c_str(), r.threads, r.isa.c_str(), r.date.c_str(), r.load_average);

    print(out, "Agreement with Embree (t tolerance %.0e relative + %.3g absolute; limit %.3g %%)\n",
          r.tolerance_relative, r.tolerance_absolute, 100.0 * r.mismatch_limit);
    print(out, "%-8s %-40s %10s %12s %13s %9s %13s %13s %10s  %s\n", "workload", "mode", "rays",
          "hit_mismatch", "prim_mismatch", "prim_ties", "geom_mismatch", "max_rel_t_err",
          "max_ng_err", "status");
    for (const WorkloadAgreement& w : r.agreement) {
        for (const auto& [mode, a] : w.by_mode)
            print(out, "%-8s %-40s %10zu %12zu %13zu %9zu %13zu %13.3g %10.3g  %s\n",
                  w.workload.c_str(), mode.c_str(), a.rays, a.hit_mismatch, a.prim_mismatch,
                  a.prim_ties, a.geom_mismatch, a.max_rel_t_err, a.max_ng_err,
                  a.passes(r.mismatch_limit) ? "ok" : "FAILED");
    }
    out << '\n';

    print(out, "Builds (ms: median [min-max] of n; MB held; bytes/triangle)\n");
    print(out, "%-7s %-14s %10s %21s %4s %9s %9s %8s\n", "engine", "config", "ms", "spread", "n",
          "MB", "peak MB", "B/tri");
    for (std::size_t i = 0; i < r.builds.size(); ++i) {
        const BuildTiming& b = r.builds[i];
        const bool traced = i == r.kdpack_build || i == r.embree_build;
        print(out, "%-7s %-14s %10.1f   [%8.1f - %8.1f] %4d %9.1f %9.1f %8.1f%s\n",
              b.engine.c_str(), b.config.c_str(), b.ms.median, b.ms.min, b.ms.max, b.samples,
              static_cast<double>(b.bytes) * 1e-6, static_cast<double>(b.peak_bytes) * 1e-6,
              bytes_per_triangle(r, b.bytes), traced ? "  (traced)" : "");
    }
    out << '\n';

    print(out, "Throughput (Mrays/s: median [min-max]; x best = / Embree's fastest mode on the "
               "workload of the same kind, x 1 = / rtcIntersect1 or rtcOccluded1; -kernel: "
               "packets prepared before the timed runs, which time the packet copies and the "
               "engine calls only)\n");
    print(out, "%-14s %-8s %-7s %-33s %9s %19s %7s %7s\n", "scene", "workload", "engine", "mode",
          "Mrays/s", "spread", "x best", "x 1");
    for (const ModeTiming& m : r.results) {
        const double best = best_embree(r, m);
        const double single = embree_single(r, m.workload);
        print(out, "%-14s %-8s %-7s %-33s %9.2f   [%6.2f - %6.2f] %7.2f %7.2f\n", r.scene.c_str(),
              m.workload.c_str(), m.engine.c_str(), m.mode.c_str(), m.mrays_per_s.median,
              m.mrays_per_s.min, m.mrays_per_s.max, ratio(m.mrays_per_s.median, best),
              ratio(m.mrays_per_s.median, single));
    }
    out << '\n';
    if (r.passed()) {
        print(out, "agreement: PASSED\n");
    } else {
        print(out,
              "agreement: FAILED (kdpack and Embree disagree on more than %.3g %% of the rays "
              "of a workload; see the table above)\n",
              100.0 * r.mismatch_limit);
    }
}

void write_json(std::ostream& out, const RunReport& r) {
    JsonWriter json(out);
    json.begin_object();
    json.key("scene");
    json.begin_object();
    json.member("name", r.scene);
    json.member("triangles", static_cast<std::uint64_t>(r.triangles));
    json.key("geometries");
    json.begin_array();
    for (const GeometryInfo& info : r.geometries) {
        json.begin_object();
        json.member("path", info.path);
        json.member("triangles", static_cast<std::uint64_t>(info.triangles));
        json.member("primary_hits", static_cast<std::uint64_t>(info.primary_hits));
        json.end_object();
    }
    json.end_array();
    json.member("diagonal", r.diagonal);
    json.member("view", r.view);
    json.member("width", r.width);
    json.member("height", r.height);
    json.end_object();
    json.member("threads", r.threads);
    json.member("isa", r.isa);
    json.member("machine", r.machine);
    json.member("date", r.date);
    json.member("load_average", r.load_average);
    json.member("command", r.command);
    json.member("passed", r.passed());

    const BuildTiming& kd = r.builds.at(r.kdpack_build);
    const BuildTiming& em = r.builds.at(r.embree_build);
    json.key("build");
    json.begin_object();
    json.member("kdpack_ms", kd.ms.median);
    json.member("embree_ms", em.ms.median);
    json.member("kdpack_bytes", static_cast<std::uint64_t>(kd.bytes));
    json.member("embree_bytes", static_cast<std::uint64_t>(em.bytes));
    json.member("kdpack_bytes_per_triangle", bytes_per_triangle(r, kd.bytes));
    json.member("embree_bytes_per_triangle", bytes_per_triangle(r, em.bytes));
    json.key("all");
    json.begin_array();
    for (const BuildTiming& b : r.builds) {
        json.begin_object();
        json.member("engine", b.engine);
        json.member("config", b.config);
        json.member("samples", b.samples);
        write_summary(json, "ms", b.ms);
        json.member("bytes", static_cast<std::uint64_t>(b.bytes));
        json.member("peak_bytes", static_cast<std::uint64_t>(b.peak_bytes));
        json.member("bytes_per_triangle", bytes_per_triangle(r, b.bytes));
        json.end_object();
    }
    json.end_array();
    json.end_object();

    json.key("results");
    json.begin_array();
    for (const ModeTiming& m : r.results) {
        json.begin_object();
        json.member("workload", m.workload);
        json.member("engine", m.engine);
        json.member("mode", m.mode);
        json.member("timing", m.kernel ? "kernel" : "call");
        json.member("mrays_per_s", m.mrays_per_s.median);
        json.member("rays", static_cast<std::uint64_t>(m.rays));
        json.member("mrays_per_s_min", m.mrays_per_s.min);
        json.member("mrays_per_s_max", m.mrays_per_s.max);
        json.member("ratio_to_embree_best", ratio(m.mrays_per_s.median, best_embree(r, m)));
        json.member("ratio_to_embree_single",
                    ratio(m.mrays_per_s.median, embree_single(r, m.workload)));
        json.end_object();
    }
    json.end_array();

    json.key("agreement");
    json.begin_object();
    for (const WorkloadAgreement& w : r.agreement) {
        json.key(w.workload);
        write_agreement(json, w.worst);
        json.member("reference", w.reference);
        json.key("by_mode");
        json.begin_object();
        for (const auto& [mode, a] : w.by_mode) {
            json.key(mode);
            write_agreement(json, a);
            json.end_object();
        }
        json.end_object();
        json.end_object();
    }
    json.end_object();
    json.key("tolerance");
    json.begin_object();
    json.member("relative", r.tolerance_relative);
    json.member("absolute", r.tolerance_absolute);
    json.member("mismatch_limit", r.mismatch_limit);
    json.end_object();
    json.end_object();
}

} // namespace kdpack::bench
