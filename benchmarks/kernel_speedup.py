#!/usr/bin/env python3
"""Speedup of each SIMD kernel over its scalar reference, from kdpack-bench-kernels.

    kdpack-bench-kernels --benchmark_repetitions=9 --benchmark_report_aggregates_only=true \\
        --benchmark_out=kernels.json --benchmark_out_format=json
    kernel_speedup.py kernels.json [--callgrind path/to/kdpack-count-instructions]

Prints a Markdown table: per kernel, width and ISA, the median ray-primitive tests per second
over the repetitions, their spread, the speedup over the scalar reference of the same kernel
and width (ratio of the medians), and with --callgrind the instructions per test of the same
kernel rounds counted by valgrind's callgrind in kdpack-count-instructions (noise-free, unlike
the times on a shared machine). The spread is the coefficient of variation across repetitions
when the JSON holds only aggregates, else the min-max range. ISAs valgrind cannot execute
(AVX-512 in valgrind <= 3.22) show "n/a".
"""
import argparse
import json
import re
import statistics
import sys

import callgrind_cases

NAME = re.compile(r"^(?P<kernel>[a-z_]+)/w(?P<width>\d+)/(?P<isa>[a-z0-9]+)$")


def read_rates(path):
    """{benchmark name: (median tests/s, spread text)} from a Google Benchmark JSON file."""
    with open(path) as f:
        data = json.load(f)
    samples, median, cv = {}, {}, {}
    for b in data["benchmarks"]:
        if b.get("error_occurred"):
            sys.exit(f"{b['name']}: {b.get('error_message', 'error')}")
        name, rate = b["run_name"], b.get("items_per_second")
        if rate is None:
            continue
        if b.get("run_type") == "aggregate":
            if b["aggregate_name"] == "median":
                median[name] = rate
            elif b["aggregate_name"] == "cv":
                cv[name] = rate
        else:
            samples.setdefault(name, []).append(rate)
    rates = {}
    for name in set(samples) | set(median):
        if name in samples and len(samples[name]) > 1:
            s = samples[name]
            rates[name] = (statistics.median(s), f"{min(s) / 1e6:.0f}-{max(s) / 1e6:.0f} M")
        elif name in median:
            rates[name] = (median[name], f"cv {100 * cv.get(name, 0.0):.1f} %")
        else:
            rates[name] = (samples[name][0], "1 run")
    return rates


def instructions_per_test(binary, width, isa):
    """{kernel: instructions per test} of the W-wide kernels of `isa`; {} where valgrind or
    the machine cannot run them."""
    if isa not in ("scalar", "sse4", "avx2") or not callgrind_cases.valgrind_available():
        return {}
    try:
        cases = callgrind_cases.count_cases(
            [binary, "--isa", isa, "--width", str(width), "--only", "kernels"], isa)
    except callgrind_cases.UnsupportedIsa:
        return {}
    return {name.split("/", 1)[1]: case.per_unit() for name, case in cases.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="--benchmark_out JSON of kdpack-bench-kernels")
    parser.add_argument("--callgrind", metavar="BINARY",
                        help="also count instructions per test with callgrind, BINARY being "
                        "kdpack-count-instructions")
    args = parser.parse_args()

    rates = read_rates(args.json)
    names = sorted((n for n in rates if NAME.match(n)),
                   key=lambda n: (int(NAME.match(n)["width"]), NAME.match(n)["kernel"],
                                  NAME.match(n)["isa"] != "scalar"))
    header = "| kernel | W | ISA | tests/s (median) | spread | speedup |"
    rule = "|---|---:|---|---:|---:|---:|"
    if args.callgrind:
        header += " instr/test |"
        rule += "---:|"
    print(header)
    print(rule)
    counts = {}  # (width, isa) -> {kernel: instructions per test}
    for name in names:
        m = NAME.match(name)
        rate, spread = rates[name]
        scalar = rates.get(f"{m['kernel']}/w{m['width']}/scalar")
        speedup = f"{rate / scalar[0]:.1f}x" if scalar else "?"
        row = (f"| {m['kernel']} | {m['width']} | {m['isa']} | {rate / 1e6:,.0f} M | {spread} "
               f"| {speedup} |")
        if args.callgrind:
            key = (int(m["width"]), m["isa"])
            if key not in counts:
                counts[key] = instructions_per_test(args.callgrind, *key)
            ipt = counts[key].get(m["kernel"])
            row += f" {ipt:.1f} |" if ipt is not None else " n/a |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
