#!/usr/bin/env python3
"""Vectorization guard, layer 4: instructions per test and per ray of the hot loops of one
ISA, counted by callgrind, against the committed baseline of the compiler family.

    instruction_guard.py --binary kdpack-count-instructions --isa avx2 --family gcc \\
        --compiler "GNU 12.2.0" --flags "-O3 -DNDEBUG" --build-type Release \\
        --baseline instruction_baseline.json --profiles DIR

Fails when a case's count grew by more than TOLERANCE over the baseline, and names the
functions whose own instructions grew most (callgrind's per-function self cost), baseline
vs now; the profiles are kept in DIR for callgrind_annotate. Exits with SKIP (ctest's
SKIP_RETURN_CODE) and says why when valgrind is missing, the build is not Release, the
machine cannot run the ISA or the family has no baseline for it.

With KDPACK_UPDATE_INSTRUCTION_BASELINE=1 in the environment (make vectorization-baseline)
it records this build's counts as the family's baseline for the ISA instead.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "benchmarks"))
import callgrind_cases  # noqa: E402

# A count may grow this much before the guard fails. Same source, compiler and flags give the
# same count to the instruction, so the margin is only for deliberate small changes to the code
# (a leaf layout, an early exit) that should not need a new baseline; the regressions it is for
# (a loop no longer vectorized, a helper no longer inlined, a libm call) grow a loop's count by
# a multiple.
TOLERANCE = 0.15
SKIP = 77
# Functions below this share of a case are not recorded (they are harness code and noise).
RECORDED_SHARE = 0.01
UPDATE_VARIABLE = "KDPACK_UPDATE_INSTRUCTION_BASELINE"


def skip(message, updating):
    """Skips, or fails when asked to record: a baseline that silently stays old would look
    re-recorded."""
    print(f"{'FAIL: cannot record' if updating else 'SKIP'}: {message}")
    sys.exit(1 if updating else SKIP)


def source_revision(path):
    """The commit of the sources, with "-dirty" if files other than the baseline `path`
    differ from it (recording one ISA changes the baseline before the next), or 'unknown'."""
    git = ["git", "-C", os.path.dirname(path)]
    try:
        commit = subprocess.run([*git, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
        changed = subprocess.run([*git, "diff", "--quiet", "HEAD", "--", ":/",
                                  f":(exclude){os.path.basename(path)}"]).returncode != 0
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("-dirty" if changed else "")


def recorded(case):
    """A case as the baseline stores it: totals and the functions above RECORDED_SHARE."""
    functions = {name: count for name, count in case.functions.items()
                 if count >= RECORDED_SHARE * case.instructions}
    return {"unit": case.unit, "units": case.units, "instructions": case.instructions,
            "functions": dict(sorted(functions.items()))}


def update(path, baseline, args, cases):
    baseline.setdefault(args.family, {})[args.isa] = {
        "compiler": args.compiler,
        "flags": args.flags,
        "recorded": f"{datetime.date.today().isoformat()}, on {source_revision(path)}",
        "cases": {name: recorded(case) for name, case in sorted(cases.items())},
    }
    with open(path, "w", encoding="utf-8") as f:
        json.dump(baseline, f, indent=1, sort_keys=True)
        f.write("\n")
    for name, case in sorted(cases.items()):
        print(f"{args.isa} {name:48} {case.per_unit():10.1f} instructions per {case.unit}")
    print(f"recorded as the {args.family} baseline for {args.isa} in {path}")


def growth_lines(old, case):
    """The functions whose own count per unit grew most, baseline -> now."""
    per = lambda count: count / case.units  # noqa: E731
    old_functions = {name: per(count) for name, count in old["functions"].items()}
    new_functions = {name: per(count) for name, count in case.functions.items()}
    growth = sorted(((new_functions.get(n, 0.0) - old_functions.get(n, 0.0), n)
                     for n in set(old_functions) | set(new_functions)), reverse=True)
    lines = []
    for delta, name in growth[:4]:
        if delta <= 0.05 * (case.per_unit() - old["instructions"] / old["units"]):
            break
        before = (f"{old_functions[name]:.1f}" if name in old_functions
                  else "not in the baseline")
        lines.append(f"    +{delta:.1f}  {name}: {before} -> {new_functions.get(name, 0.0):.1f}")
    return lines


def compare(baseline_isa, args, cases):
    """Prints one line per case; returns the failure messages."""
    failures = []
    old_cases = baseline_isa["cases"]
    for name in sorted(set(old_cases) | set(cases)):
        if name not in cases:
            failures.append(f"FAIL {args.isa} {name}: in the baseline but not counted (renamed "
                            "or removed? re-record with `make vectorization-baseline`)")
            continue
        case = cases[name]
        if name not in old_cases:
            failures.append(f"FAIL {args.isa} {name}: not in the baseline (a new case: record "
                            "it with `make vectorization-baseline`)")
            continue
        old = old_cases[name]
        before, now = old["instructions"] / old["units"], case.per_unit()
        change = now / before - 1.0
        verdict = "ok"
        if change > TOLERANCE:
            verdict = "FAIL"
            failures.append("\n".join([
                f"FAIL {args.isa} {name}: {now:.1f} instructions per {case.unit}, baseline "
                f"{before:.1f} ({100 * change:+.1f} %, more than {100 * TOLERANCE:.0f} %)",
                f"  where they grew (instructions per {case.unit} in each function's own code, "
                "inlined code included; baseline -> now):",
                *growth_lines(old, case),
                f"  profile: callgrind_annotate {case.profile}"]))
        elif change < -TOLERANCE:
            verdict = "ok (fewer: re-record the baseline to keep the guard's margin)"
        print(f"{args.isa} {name:48} {before:10.1f} -> {now:10.1f} per {case.unit:4} "
              f"{100 * change:+6.1f} %  {verdict}")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", required=True, help="kdpack-count-instructions")
    parser.add_argument("--isa", required=True, choices=["scalar", "sse4", "avx2"])
    parser.add_argument("--family", required=True, help="gcc, clang, ... (the baseline's key)")
    parser.add_argument("--compiler", required=True, help="compiler and version, for the record")
    parser.add_argument("--flags", default="", help="the build's compile flags, for the record")
    parser.add_argument("--build-type", required=True)
    parser.add_argument("--baseline", required=True, help="the baseline JSON file")
    parser.add_argument("--profiles", required=True, help="folder for the callgrind dumps")
    args = parser.parse_args()
    updating = os.environ.get(UPDATE_VARIABLE) == "1"

    if args.build_type != "Release":
        skip(f"the instruction baseline is of Release builds; this is a {args.build_type} build",
             updating)
    if not callgrind_cases.valgrind_available():
        skip("valgrind is not installed (apt-get install valgrind): instruction counts not "
             "checked", updating)
    baseline = {}
    if os.path.exists(args.baseline):
        with open(args.baseline, encoding="utf-8") as f:
            baseline = json.load(f)
    old = baseline.get(args.family, {}).get(args.isa)
    if not updating and old is None:
        skip(f"{args.baseline} has no {args.family} baseline for {args.isa} (compiler "
             f"{args.compiler}); record one with `make vectorization-baseline`", updating)
    try:
        cases = callgrind_cases.count_cases([args.binary, "--isa", args.isa], args.isa,
                                            profiles=args.profiles)
    except callgrind_cases.UnsupportedIsa as e:
        skip(str(e), updating)
    except callgrind_cases.CountError as e:
        print(f"FAIL: {e}")
        return 1
    if updating:
        update(args.baseline, baseline, args, cases)
        return 0

    print(f"{args.isa}: {args.compiler} {args.flags} against the {args.family} baseline "
          f"({old['compiler']} {old['flags']}, {old['recorded']}); "
          f"tolerance {100 * TOLERANCE:.0f} %")
    other_build = (args.compiler, args.flags) != (old["compiler"], old["flags"])
    if other_build:
        print("note: this build's compiler or flags differ from the baseline's")
    failures = compare(old, args, cases)
    for failure in failures:
        print(failure)
    if failures:
        print(f"{len(failures)} case(s) failed. If the change is intended, re-record the "
              f"baseline: make vectorization-baseline (docs/vectorization.md, layer 4)")
        if other_build:
            print(f"(the baseline is of {old['compiler']} {old['flags']}: part of the growth "
                  "may be this compiler's or these flags')")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
