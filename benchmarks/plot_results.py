#!/usr/bin/env python3
"""Bar charts of kdpack-bench JSON reports.

    python3 benchmarks/plot_results.py -o docs/img RESULT.json [RESULT.json ...]

For every report writes OUTDIR/bench-<scene>.png: Mrays/s (median, with the min-max spread as
error bars) of every engine/mode, grouped by workload. With two or more reports it also writes
OUTDIR/bench-ratios.png: kdpack's fastest mode divided by Embree's fastest mode, per workload
and scene. --markdown FILE also writes the Markdown tables docs/benchmarks.md shows (throughput
per mode and workload, agreement, builds). Needs python3-matplotlib (Debian package; run it
with /usr/bin/python3 if another python3 comes first on PATH).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

ENGINE_COLOURS = {"kdpack": "tab:blue", "embree": "tab:orange"}


def load(path):
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    for key in ("scene", "results", "threads"):
        if key not in report:
            sys.exit(f"{path}: not a kdpack-bench report (no '{key}')")
    return report


def workloads(report):
    names = []
    for r in report["results"]:
        if r["workload"] not in names:
            names.append(r["workload"])
    return names


def modes(report):
    """(engine, mode) pairs in report order, kdpack first."""
    pairs = []
    for r in report["results"]:
        pair = (r["engine"], r["mode"])
        if pair not in pairs:
            pairs.append(pair)
    return sorted(pairs, key=lambda p: p[0] != "kdpack")


def generic_mode(mode):
    """rtcOccluded16 and rtcIntersect16 (with or without the coherent flag, which the driver
    sets for primary rays only) share a bar position and a table row: the same query."""
    return mode.replace("rtcOccluded", "rtcIntersect").replace(" coherent", "")


def plot_report(report, out_path):
    names = workloads(report)
    pairs = []
    for engine, mode in modes(report):
        key = (engine, generic_mode(mode))
        if key not in pairs:
            pairs.append(key)
    by_key = {(r["workload"], r["engine"], generic_mode(r["mode"])): r for r in report["results"]}
    width = 0.8 / max(len(pairs), 1)
    fig, ax = plt.subplots(figsize=(max(8, 1.1 * len(names) * len(pairs) * 0.5), 5))
    kd_shades = plt.cm.Blues([0.45 + 0.5 * i / 5 for i in range(6)])
    em_shades = plt.cm.Oranges([0.35 + 0.6 * i / 8 for i in range(9)])
    kd_i = em_i = 0
    for j, (engine, mode) in enumerate(pairs):
        if engine == "kdpack":
            colour = kd_shades[kd_i % len(kd_shades)]
            kd_i += 1
        else:
            colour = em_shades[em_i % len(em_shades)]
            em_i += 1
        xs, ys, lo, hi = [], [], [], []
        for i, w in enumerate(names):
            r = by_key.get((w, engine, mode))
            if r is None:
                continue
            xs.append(i + (j - (len(pairs) - 1) / 2) * width)
            ys.append(r["mrays_per_s"])
            lo.append(r["mrays_per_s"] - r.get("mrays_per_s_min", r["mrays_per_s"]))
            hi.append(r.get("mrays_per_s_max", r["mrays_per_s"]) - r["mrays_per_s"])
        ax.bar(xs, ys, width, yerr=[lo, hi], capsize=2, color=colour,
               edgecolor="black", linewidth=0.3, label=f"{engine} {mode}")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names)
    ax.set_ylabel("Mrays/s (median of repetitions, bars: min-max)")
    scene = report["scene"]
    status = "" if report.get("passed", True) else "  [agreement FAILED]"
    ax.set_title(f"{scene['name']} ({scene['triangles']:,} triangles), "
                 f"{report['threads']} threads, {report.get('isa', '?')}{status}")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def best(report, workload, engine):
    rates = [r["mrays_per_s"] for r in report["results"]
             if r["workload"] == workload and r["engine"] == engine]
    return max(rates) if rates else 0.0


def plot_ratios(reports, out_path):
    names = []
    for report in reports:
        for w in workloads(report):
            if w not in names:
                names.append(w)
    width = 0.8 / len(reports)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for j, report in enumerate(reports):
        xs, ys = [], []
        for i, w in enumerate(names):
            embree = best(report, w, "embree")
            if embree > 0:
                xs.append(i + (j - (len(reports) - 1) / 2) * width)
                ys.append(best(report, w, "kdpack") / embree)
        ax.bar(xs, ys, width, label=report["scene"]["name"], edgecolor="black", linewidth=0.3)
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names)
    ax.set_ylabel("kdpack best / Embree best (Mrays/s)")
    ax.set_title("kdpack's fastest mode relative to Embree's fastest mode")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def markdown(reports):
    """Per report: Mrays/s of every mode per workload (median, with ratio to Embree's best),
    the agreement counts and the builds."""
    lines = []
    for report in reports:
        scene = report["scene"]
        names = workloads(report)
        lines.append(f"### {scene['name']} ({scene['triangles']:,} triangles)\n")
        lines.append(f"`{report.get('command', '')}` -- {report.get('date', '')}, load average "
                     f"{report.get('load_average', 0):.1f}, {report['threads']} threads, "
                     f"kdpack ISA {report.get('isa', '?')}, view {scene.get('view', '?')}\n")
        lines.append("| engine | mode | " + " | ".join(names) + " |")
        lines.append("|---|---|" + "---:|" * len(names))
        by_key = {}
        for r in report["results"]:
            by_key[(r["engine"], generic_mode(r["mode"]), r["workload"])] = r
        rows = []
        for r in report["results"]:
            key = (r["engine"], generic_mode(r["mode"]))
            if key not in rows:
                rows.append(key)
        for engine, mode in rows:
            cells = []
            for w in names:
                r = by_key.get((engine, mode, w))
                if r is None:
                    cells.append("")
                    continue
                cells.append(f"{r['mrays_per_s']:.2f} ({r.get('ratio_to_embree_best', 0):.2f}x)")
            lines.append(f"| {engine} | {mode} | " + " | ".join(cells) + " |")
        lines.append("\nMrays/s, median of the repetitions (in brackets: / Embree's fastest mode "
                     "on that workload).\n")
        lines.append("| workload | rays | hit_mismatch | prim_mismatch | prim_ties | "
                     "max_rel_t_err |")
        lines.append("|---|---:|---:|---:|---:|---:|")
        for w, a in report.get("agreement", {}).items():
            lines.append(f"| {w} | {a['rays']:,} | {a['hit_mismatch']} | {a['prim_mismatch']} | "
                         f"{a.get('prim_ties', 0)} | {a['max_rel_t_err']:.2g} |")
        status = "passed" if report.get("passed", True) else "**FAILED**"
        lines.append(f"\nAgreement (worst kdpack mode against Embree ROBUST rtcIntersect1): "
                     f"{status}.\n")
        lines.append("| engine | build | ms (median) | MB | bytes/triangle |")
        lines.append("|---|---|---:|---:|---:|")
        for b in report["build"].get("all", []):
            lines.append(f"| {b['engine']} | {b['config']} | {b['ms']['median']:.0f} | "
                         f"{b['bytes'] / 1e6:.1f} | {b['bytes_per_triangle']:.0f} |")
        lines.append("")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reports", nargs="+", help="kdpack-bench --json files")
    parser.add_argument("-o", "--outdir", default=".", help="folder for the PNG files")
    parser.add_argument("--markdown", help="also write Markdown tables to this file")
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    reports = [load(p) for p in args.reports]
    for report in reports:
        path = os.path.join(args.outdir, f"bench-{report['scene']['name']}.png")
        plot_report(report, path)
        print(path)
    if len(reports) > 1:
        path = os.path.join(args.outdir, "bench-ratios.png")
        plot_ratios(reports, path)
        print(path)
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(markdown(reports))
        print(args.markdown)


if __name__ == "__main__":
    main()
