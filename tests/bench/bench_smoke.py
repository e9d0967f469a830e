#!/usr/bin/env python3
"""Smoke run of kdpack-bench: a small image on a small scene, every workload, engine and mode,
then checks the exit status, the PNG and the JSON report's shape (the fields docs/benchmarks.md
lists), and that every -kernel mode gives exactly the answers of the mode it is the variant of.

    bench_smoke.py <kdpack-bench binary> <output dir>
    bench_smoke.py <kdpack-bench binary> <output dir> MESH MESH...   (one geometry per mesh)
"""
import json
import os
import subprocess
import sys

SKIP = 77  # ctest SKIP_RETURN_CODE

KDPACK_MODES = ["single", "packet4", "packet8", "packet16", "stream", "group16"]
WORKLOADS = ["primary", "shadow", "ao", "diffuse"]


def kernel_pairs(workload):
    """(engine, whole-call mode) of every mode that has a -kernel variant on the workload."""
    closest = workload in ("primary", "diffuse")
    coherent = " coherent" if workload == "primary" else ""
    call = "rtcIntersect" if closest else "rtcOccluded"
    pairs = [("kdpack", "group16")]
    for w in (4, 8, 16):
        pairs += [("kdpack", f"packet{w}"), ("embree", f"{call}{w}{coherent}")]
    return pairs


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check_number(obj, key, where, kind=(int, float)):
    if key not in obj:
        fail(f"{where}: missing '{key}'")
    if isinstance(obj[key], bool) or not isinstance(obj[key], kind):
        fail(f"{where}: '{key}' is {obj[key]!r}, expected {kind}")


def check_report(report):
    scene = report.get("scene")
    if not isinstance(scene, dict) or not isinstance(scene.get("name"), str):
        fail("scene.name missing")
    check_number(scene, "triangles", "scene", int)
    check_number(report, "threads", "report", int)
    if not isinstance(report.get("isa"), str):
        fail("isa missing")
    build = report.get("build")
    for key in ("kdpack_ms", "embree_ms"):
        check_number(build, key, "build")
    for key in ("kdpack_bytes", "embree_bytes"):
        check_number(build, key, "build", int)
        if build[key] <= 0:
            fail(f"build.{key} = {build[key]}")
    results = report.get("results")
    if not isinstance(results, list) or not results:
        fail("results missing or empty")
    seen = set()
    for r in results:
        for key in ("workload", "engine", "mode"):
            if not isinstance(r.get(key), str):
                fail(f"result without '{key}': {r}")
        if r["engine"] not in ("kdpack", "embree"):
            fail(f"engine {r['engine']!r}")
        check_number(r, "mrays_per_s", "result")
        check_number(r, "rays", "result", int)
        if r["mrays_per_s"] <= 0 or r["rays"] <= 0:
            fail(f"empty result {r}")
        seen.add((r["workload"], r["engine"], r["mode"]))
    for w in WORKLOADS:
        for m in KDPACK_MODES:
            if (w, "kdpack", m) not in seen:
                fail(f"no kdpack {m} result for {w}")
        single = "rtcIntersect1" if w in ("primary", "diffuse") else "rtcOccluded1"
        if (w, "embree", single) not in seen:
            fail(f"no embree {single} result for {w}")
        expected = "kernel" if r["mode"].endswith("-kernel") else "call"
        if r.get("timing") != expected:
            fail(f"result {r['engine']}/{r['mode']}: timing {r.get('timing')!r}")
    agreement = report.get("agreement")
    for w in WORKLOADS:
        a = agreement.get(w) if isinstance(agreement, dict) else None
        if not isinstance(a, dict):
            fail(f"agreement.{w} missing")
        for key in ("rays", "hit_mismatch", "prim_mismatch", "geom_mismatch"):
            check_number(a, key, f"agreement.{w}", int)
        check_number(a, "max_rel_t_err", f"agreement.{w}")
        check_number(a, "max_ng_err", f"agreement.{w}")
        # The kernel variant gives the engine the same packets: the same answers, so the very
        # same agreement counts as the whole-call mode.
        by_mode = a.get("by_mode", {})
        for engine, mode in kernel_pairs(w):
            if (w, engine, mode + "-kernel") not in seen:
                fail(f"no {engine} {mode}-kernel result for {w}")
            call = by_mode.get(f"{engine}/{mode}")
            kernel = by_mode.get(f"{engine}/{mode}-kernel")
            if call is None or kernel is None:
                fail(f"agreement.{w}.by_mode lacks {engine}/{mode} or its -kernel variant")
            if kernel != call:
                fail(f"{w}: {engine}/{mode}-kernel agreement {kernel} differs from {call}")


def run_bench(binary, out_dir, args):
    """Runs kdpack-bench with `args` plus the small sizes; returns its JSON report."""
    os.makedirs(out_dir, exist_ok=True)
    json_path = os.path.join(out_dir, "smoke.json")
    if os.path.exists(json_path):
        os.remove(json_path)
    cmd = [binary] + args + ["--reps", "1", "--build-reps", "1", "--json", json_path]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    print(run.stdout)
    print(run.stderr, file=sys.stderr)
    if run.returncode != 0:
        fail(f"exit status {run.returncode}")
    if "agreement: PASSED" not in run.stdout:
        fail("stdout does not say the agreement passed")
    with open(json_path, encoding="utf-8") as f:
        report = json.load(f)
    check_report(report)
    return report


def check_geometries(binary, out_dir, meshes):
    """One geometry per mesh, in order: counts, paths, every geometry seen, agreement."""
    report = run_bench(binary, out_dir, [a for m in meshes for a in ("--scene", m)] +
                       ["--width", "64", "--height", "64"])
    geometries = report["scene"].get("geometries")
    if not isinstance(geometries, list) or len(geometries) != len(meshes):
        fail(f"scene.geometries {geometries!r}, expected {len(meshes)} entries")
    for g, mesh in zip(geometries, meshes):
        if g.get("path") != mesh:
            fail(f"geometry path {g.get('path')!r}, expected {mesh}")
        check_number(g, "triangles", "geometry", int)
        check_number(g, "primary_hits", "geometry", int)
        if g["primary_hits"] <= 0:
            fail(f"no primary ray hits {mesh}: the geom_id check sees nothing of it")
    if sum(g["triangles"] for g in geometries) != report["scene"]["triangles"]:
        fail("scene.triangles is not the sum over the geometries")
    for w in WORKLOADS:
        for mode, a in report["agreement"][w]["by_mode"].items():
            if a["geom_mismatch"] != 0:
                fail(f"{w}: {mode} has {a['geom_mismatch']} geom_id mismatches")
    print(f"bench geometries: OK ({len(meshes)} geometries)")


def main():
    binary, out_dir = sys.argv[1], sys.argv[2]
    if len(sys.argv) > 3:
        check_geometries(binary, out_dir, sys.argv[3:])
        return
    scenes = os.environ.get("KDPACK_SCENES_DIR", "")
    scene = os.path.join(scenes, "teapot.ply.gz")
    if not os.path.exists(scene):
        print(f"SKIP: {scene} not found (set KDPACK_SCENES_DIR to the shared meshes)")
        sys.exit(SKIP)
    png_path = os.path.join(out_dir, "smoke.png")
    if os.path.exists(png_path):
        os.remove(png_path)
    report = run_bench(binary, out_dir, ["--scene", scene, "--width", "96", "--height", "64",
                                         "--png", png_path])
    with open(png_path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            fail("--png did not write a PNG")
    if len(report["scene"]["geometries"]) != 1 or report["scene"]["geometries"][0]["path"] != scene:
        fail(f"scene.geometries {report['scene']['geometries']}")
    if report["scene"]["name"] != "teapot" or report["scene"]["triangles"] != 6320:
        fail(f"scene {report['scene']}")
    if report["agreement"]["primary"]["rays"] != 96 * 64:
        fail("primary agreement does not cover every pixel")
    # A bad option is an error (status 2), not a crash or a silent default.
    bad = subprocess.run([binary, "--threads", "3"], capture_output=True, text=True)
    if bad.returncode != 2 or "--threads" not in bad.stderr:
        fail(f"--threads 3 gave status {bad.returncode}: {bad.stderr}")
    print("bench smoke: OK")


if __name__ == "__main__":
    main()
