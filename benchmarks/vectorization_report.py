#!/usr/bin/env python3
"""The vectorization report: kernels and traversal per compiler and ISA (make vectorization-report).

    vectorization_report.py --out DIR [--quick | --instructions-only] BUILD_DIR [BUILD_DIR ...]

Each BUILD_DIR is a Release build (one per compiler) holding kdpack-bench-kernels,
kdpack-traversal-stats and kdpack-count-instructions. For every ISA the machine runs it
measures
  - the kernel micro-benchmarks (kdpack-bench-kernels): median ray-primitive tests per second,
    the speedup over the scalar reference of the same width and that speedup divided by the
    width W (1.0 = the ideal W-fold speedup), and instructions per test (callgrind);
  - the traversal forms of kdpack-traversal-stats on one scene (a shared scene if found, else
    the built-in procedural one; the report says which), primary rays, closest hit: Mrays/s
    of one thread and instructions per ray (callgrind).
Instruction counts exist for the ISAs valgrind runs (scalar, sse4, avx2). Writes DIR/report.json,
DIR/report.md and the plots DIR/kernels.png, DIR/traversal.png (python3-matplotlib).
Times mean something only on a quiet machine; instruction counts do not depend on the load.
"""
import argparse
import datetime
import glob
import json
import os
import re
import subprocess
import sys

import callgrind_cases
import kernel_speedup

COUNTED_ISAS = ("scalar", "sse4", "avx2")  # what valgrind 3.19 executes
WIDTH = {"sse4": 4, "avx2": 8, "avx512": 16}
SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(command, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, check=True, **kwargs).stdout


def machine():
    fields = dict(line.split(":", 1) for line in run(["lscpu"]).splitlines() if ":" in line)
    flags = fields.get("Flags", "").split()
    isa_flags = [f for f in flags if re.match(r"(sse4|avx|fma|bmi|f16c|popcnt)", f)]
    return {"cpu": fields.get("Model name", "?").strip(), "cpus": fields.get("CPU(s)", "?").strip(),
            "isa_flags": " ".join(isa_flags), "load": os.getloadavg()[0]}


def build_info(build):
    """Compiler, version and flags of a build directory, from CMake's files."""
    cache = {}
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^([A-Za-z0-9_]+):[A-Z]+=(.*)$", line.rstrip("\n"))
            if m:
                cache[m[1]] = m[2]
    if cache.get("CMAKE_BUILD_TYPE") != "Release":
        sys.exit(f"{build}: not a Release build")
    compiler = {}
    for path in glob.glob(os.path.join(build, "CMakeFiles", "*", "CMakeCXXCompiler.cmake")):
        with open(path, encoding="utf-8") as f:
            compiler.update(re.findall(r'set\(CMAKE_CXX_COMPILER_(ID|VERSION) "([^"]*)"\)',
                                       f.read()))
    base = f"{cache.get('CMAKE_CXX_FLAGS', '')} {cache.get('CMAKE_CXX_FLAGS_RELEASE', '')}"
    flags = {"base": base.strip()}
    for isa in WIDTH:
        path = os.path.join(build, "kernels", "CMakeFiles", f"kdpack_kernels_{isa}.dir",
                            "flags.make")
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                m = re.search(r"^CXX_FLAGS = (.*)$", f.read(), re.M)
                flags[isa] = m[1] if m else "?"
    family = {"GNU": "gcc"}.get(compiler.get("ID"), compiler.get("ID", "?").lower())
    version = compiler.get("VERSION", "?")
    return {"build": build, "label": f"{family} {'.'.join(version.split('.')[:2])}",
            "compiler": f"{compiler.get('ID', '?')} {version} ({cache.get('CMAKE_CXX_COMPILER')})",
            "flags": flags, "scenes_dir": cache.get("KDPACK_SCENES_DIR")}


def tool(build, name):
    for sub in ("benchmarks", os.path.join("tests", "vectorization")):
        path = os.path.join(build, sub, name)
        if os.path.exists(path):
            return path
    sys.exit(f"{build}: {name} not built (make vectorization-report builds it)")


def find_scene(name, scenes_dirs):
    """The path of shared scene `name` in the first of `scenes_dirs` holding it, or None."""
    for folder in scenes_dirs:
        if folder and os.path.exists(os.path.join(folder, name)):
            return os.path.join(folder, name)
    return None


def kernel_rows(info, isas, args):
    rates = {}
    if not args.instructions_only:
        out = os.path.join(args.out, f"kernels-{os.path.basename(info['build'])}.json")
        run([tool(info["build"], "kdpack-bench-kernels"), f"--benchmark_out={out}",
             "--benchmark_out_format=json", f"--benchmark_repetitions={args.repetitions}",
             "--benchmark_report_aggregates_only=true", f"--benchmark_min_time={args.min_time}"])
        rates = kernel_speedup.read_rates(out)
    counter = tool(info["build"], "kdpack-count-instructions")
    rows = []
    for isa in isas:
        if isa == "scalar":
            continue
        w = WIDTH[isa]
        counts = kernel_speedup.instructions_per_test(counter, w, isa)
        scalar_counts = kernel_speedup.instructions_per_test(counter, w, "scalar")
        kernels = sorted(scalar_counts) or sorted({n.split("/")[0] for n in rates})
        for kernel in kernels:
            row = {"kernel": kernel, "isa": isa, "width": w,
                   "instructions_per_test": counts.get(kernel),
                   "scalar_instructions_per_test": scalar_counts.get(kernel)}
            rate, scalar = rates.get(f"{kernel}/w{w}/{isa}"), rates.get(f"{kernel}/w{w}/scalar")
            if rate and scalar:
                row.update(tests_per_s=rate[0], spread=rate[1], speedup=rate[0] / scalar[0],
                           speedup_per_lane=rate[0] / scalar[0] / w)
            rows.append(row)
    return rows


def traversal_rows(info, isas, scene, args):
    stats = tool(info["build"], "kdpack-traversal-stats")
    rows = {}
    for isa in isas:
        if not args.instructions_only:
            text = run([stats, "--size", str(args.size), "--reps", str(args.reps), "--isa", isa,
                        scene])
            header = re.search(r"^\| rays \|(.*)\|$", text, re.M)[1].split("|")
            primary = re.search(r"^\| primary \|(.*)\|$", text, re.M)[1].split("|")
            for form, rate in zip(header, primary):
                rows.setdefault((form.strip(), isa), {})["mrays_per_s"] = float(rate)
        if isa in COUNTED_ISAS:
            cases = callgrind_cases.count_cases(
                [stats, "--size", str(args.count_size), "--count", "--isa", isa, scene], isa)
            for name, case in cases.items():
                form = name.split("/")[1]
                rows.setdefault((form, isa), {})["instructions_per_ray"] = case.per_unit()
    return [{"form": form, "isa": isa, **values} for (form, isa), values in rows.items()]


def fmt(value, pattern):
    return "n/a" if value is None else pattern.format(value)


def table(title, note, row_keys, columns, cell):
    """A markdown table: one row per key, one column per (build label, ISA)."""
    lines = [f"### {title}", "", note, "",
             "| | " + " | ".join(f"{label} {isa}" for label, isa in columns) + " |",
             "|---|" + "---:|" * len(columns)]
    for key in row_keys:
        lines.append(f"| {key} | " + " | ".join(cell(key, c) for c in columns) + " |")
    return "\n".join(lines) + "\n"


def markdown(report):
    builds = report["builds"]
    lines = [f"# kdpack vectorization report ({report['date']}, commit {report['commit']})", "",
             f"Machine: {report['machine']['cpu']}, {report['machine']['cpus']} CPUs; ISA flags: "
             f"{report['machine']['isa_flags']}; load average {report['machine']['load']:.1f} at "
             f"the start, {report['load_at_end']:.1f} at the end.", "",
             f"Scene: {report['scene']}. Settings: {report['settings']}.", "",
             "| compiler | build | flags (base) | " + " | ".join(f"{i} TUs" for i in WIDTH) + " |",
             "|---|---|---|" + "---|" * len(WIDTH)]
    for b in builds:
        lines.append(f"| {b['compiler']} | {b['build']} | `{b['flags']['base']}` | "
                     + " | ".join(f"`{b['flags'].get(i, '?')}`" for i in WIDTH) + " |")
    lines.append("")
    by = {(b["label"], r["isa"], r["kernel"]): r for b in builds for r in b["kernels"]}
    kernels = sorted({r["kernel"] for b in builds for r in b["kernels"]})
    kcols = sorted({(b["label"], r["isa"]) for b in builds for r in b["kernels"]},
                   key=lambda c: (c[0], WIDTH[c[1]]))
    timed = any("speedup" in r for b in builds for r in b["kernels"])
    if timed:
        def speedup(kernel, column):
            row = by.get((*column, kernel), {})
            if "speedup" not in row:
                return "n/a"
            return f"{row['speedup']:.1f}x ({row['speedup_per_lane']:.2f})"

        lines.append(table(
            "Kernels: speedup over scalar (per lane)", "Median tests/s of the ISA over the scalar "
            "reference at the same width W; in brackets speedup / W (1.00 = W-fold).", kernels,
            kcols, speedup))

    def instructions(kernel, column):
        row = by.get((*column, kernel), {})
        scalar, simd = row.get("scalar_instructions_per_test"), row.get("instructions_per_test")
        if scalar is None or simd is None:
            return "n/a"
        return f"{scalar:.1f} -> {simd:.1f} ({scalar / simd:.1f}x)"

    lines.append(table(
        "Kernels: instructions per test", "callgrind: the scalar reference at the same W -> the "
        "ISA (their ratio).", kernels, [c for c in kcols if c[1] in COUNTED_ISAS], instructions))
    tby = {(b["label"], r["isa"], r["form"]): r for b in builds for r in b["traversal"]}
    forms = list(dict.fromkeys(r["form"] for b in builds for r in b["traversal"]))
    tcols = sorted({(b["label"], r["isa"]) for b in builds for r in b["traversal"]},
                   key=lambda c: (c[0], WIDTH.get(c[1], 1)))
    for key, title, pattern in (("mrays_per_s", "Traversal: Mrays/s, one thread", "{:.2f}"),
                                ("instructions_per_ray", "Traversal: instructions per ray",
                                 "{:.0f}")):
        cols = [c for c in tcols if any(key in tby.get((c[0], c[1], f), {}) for f in forms)]
        if cols:
            lines.append(table(title, "Primary rays, closest hit (kdpack-traversal-stats).", forms,
                               cols, lambda f, c: fmt(tby.get((c[0], c[1], f), {}).get(key),
                                                      pattern)))
    return "\n".join(lines)


def plots(report, out):
    """Bar charts where they read better than the tables (times only; skipped without
    matplotlib). Returns the files written."""
    written = []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("note: no matplotlib (python3-matplotlib): plots skipped", file=sys.stderr)
        return written
    for name, rows_of, key, label, ylabel in (
            ("kernels", "kernels", "speedup_per_lane", "kernel", "speedup / W (1 = ideal)"),
            ("traversal", "traversal", "mrays_per_s", "form", "Mrays/s, one thread")):
        series = [(f"{b['label']} {isa}", {r[label]: r[key] for r in b[rows_of]
                                           if r["isa"] == isa and r.get(key) is not None})
                  for b in report["builds"] for isa in ("scalar", *WIDTH)]
        series = [s for s in series if s[1]]
        if not series:
            continue
        keys = list(dict.fromkeys(k for _, values in series for k in values))
        fig, ax = plt.subplots(figsize=(max(8, len(keys) * 0.9), 5))
        step = 0.8 / len(series)
        for i, (title, values) in enumerate(series):
            ax.bar([j + i * step for j in range(len(keys))], [values.get(k, 0) for k in keys],
                   step, label=title)
        ax.set_xticks([j + 0.4 - step / 2 for j in range(len(keys))])
        ax.set_xticklabels(keys, rotation=40, ha="right", fontsize=8)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"{name}.png"), dpi=100)
        plt.close(fig)
        written.append(f"{name}.png")
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("builds", nargs="+", help="Release build directories, one per compiler")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--scene", default="sponza-dabrovic.ply.gz",
                        help="shared scene (falls back to the procedural 'default' scene)")
    parser.add_argument("--size", type=int, default=512, help="image side of the timed rays")
    parser.add_argument("--reps", type=int, default=5, help="timed traversal repetitions")
    parser.add_argument("--count-size", type=int, default=128,
                        help="image side of the rays counted under callgrind")
    parser.add_argument("--repetitions", type=int, default=9, help="kernel benchmark repetitions")
    parser.add_argument("--min-time", default="0.5", help="--benchmark_min_time per repetition")
    parser.add_argument("--quick", action="store_true",
                        help="tiny sizes and one repetition: checks that the report runs")
    parser.add_argument("--instructions-only", action="store_true",
                        help="no timing: only the callgrind counts (load-independent)")
    args = parser.parse_args()
    if args.quick:
        args.size, args.reps, args.count_size, args.repetitions, args.min_time = 32, 1, 32, 1, "0"
    os.makedirs(args.out, exist_ok=True)

    infos = [build_info(b) for b in args.builds]
    # Where kdpack_tools::shared_scene looks: the environment first, then (the builds'
    # KDPACK_SCENES_DIR defaults to it) ../shared/scenes/ply next to the sources.
    dirs = [os.environ.get("KDPACK_SCENES_DIR")] + [i["scenes_dir"] for i in infos]
    scene_path = find_scene(args.scene, dirs)
    scene = scene_path or "default"
    report = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": run(["git", "-C", SOURCE, "describe", "--always", "--dirty"]).strip(),
        "machine": machine(),
        "scene": (f"shared scene {args.scene}" if scene_path else
                  f"the procedural 'default' scene ({args.scene} not found)"),
        "settings": (f"instruction counts only, {args.count_size}^2 rays" if args.instructions_only
                     else f"kernels {args.repetitions} repetitions of >= {args.min_time} s; "
                          f"traversal {args.size}^2 rays, median of {args.reps}; instruction "
                          f"counts on {args.count_size}^2 rays"),
        "builds": [],
    }
    for info in infos:
        print(f"{info['label']}: {info['build']}", file=sys.stderr, flush=True)
        isas = run([tool(info["build"], "kdpack-count-instructions"), "--supported"]).split()
        if args.instructions_only:
            isas = [i for i in isas if i in COUNTED_ISAS]
        info["isas"] = isas
        info["kernels"] = kernel_rows(info, isas, args)
        info["traversal"] = traversal_rows(info, isas, scene, args)
        report["builds"].append(info)
    report["load_at_end"] = os.getloadavg()[0]
    with open(os.path.join(args.out, "report.json"), "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1)
    with open(os.path.join(args.out, "report.md"), "w", encoding="utf-8") as f:
        f.write(markdown(report))
    written = plots(report, args.out)
    files = [os.path.join(args.out, n) for n in ["report.md", "report.json", *written]]
    print(f"wrote {', '.join(files)}", file=sys.stderr)


if __name__ == "__main__":
    main()
