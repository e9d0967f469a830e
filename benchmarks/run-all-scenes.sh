#!/usr/bin/env bash
# kdpack-bench on every shared scene and on the built-in default scene, one JSON report per
# scene, then PNG charts and Markdown tables (benchmarks/plot_results.py).
#
#   bash benchmarks/run-all-scenes.sh [--update-docs] BUILD_DIR OUT_DIR [kdpack-bench options...]
#
# Scenes: every *.ply.gz in ${KDPACK_SCENES_DIR:-<repo>/../shared/scenes/ply}, then the
# default scene. OUT_DIR gets <scene>.json, <scene>.txt (the driver's tables), run.log
# (machine, load average before and after each scene, exit status) and, from plot_results.py,
# bench-*.png and tables.md. --update-docs also writes the charts to docs/img and replaces
# the generated part of docs/benchmarks.md (between its BEGIN/END markers) with the tables.
# A scene whose agreement FAILS (exit 1) or that errors (exit 2) is recorded and the others
# still run; the script's exit status is the worst one seen.
set -uo pipefail

update_docs=0
if [[ ${1:-} == --update-docs ]]; then
    update_docs=1
    shift
fi
if [[ $# -lt 2 ]]; then
    echo "usage: $0 [--update-docs] BUILD_DIR OUT_DIR [kdpack-bench options...]" >&2
    exit 2
fi
build_dir=$1
out_dir=$2
shift 2
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenes_dir=${KDPACK_SCENES_DIR:-$repo/../shared/scenes/ply}
bench="$build_dir/benchmarks/kdpack-bench"
# matplotlib is a Debian package: the system interpreter has it even when another python3
# comes first on PATH.
python=${PYTHON:-/usr/bin/python3}

if [[ ! -x "$bench" ]]; then
    echo "error: $bench not found; build it: cmake --build $build_dir --target kdpack-bench" >&2
    exit 2
fi
shopt -s nullglob
scenes=("$scenes_dir"/*.ply.gz)
if [[ ${#scenes[@]} -eq 0 ]]; then
    echo "warning: no *.ply.gz in $scenes_dir: only the default scene runs" >&2
fi
mkdir -p "$out_dir"
log="$out_dir/run.log"
{
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n1), $(nproc) CPUs"
    echo "commit: $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
    echo "bench: $bench $*"
} | tee "$log" >&2

worst=0
reports=()
run_one() { # name, kdpack-bench scene arguments...
    local name=$1
    shift
    echo "[$name] start, load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log" >&2
    local start=$SECONDS
    rm -f "$out_dir/$name.json" # a stale report must not stand in for a run that failed
    "$bench" "$@" --json "$out_dir/$name.json" "${extra[@]}" >"$out_dir/$name.txt"
    local status=$?
    [[ -s "$out_dir/$name.json" ]] && reports+=("$out_dir/$name.json")
    echo "[$name] exit $status after $((SECONDS - start)) s," \
         "load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log" >&2
    ((status > worst)) && worst=$status
}

extra=("$@")
for scene in "${scenes[@]}"; do
    name=$(basename "$scene")
    run_one "${name%%.*}" --scene "$scene"
done
run_one default

if [[ ${#reports[@]} -eq 0 ]]; then
    echo "error: no JSON report was written" >&2
    exit 2
fi
"$python" "$repo/benchmarks/plot_results.py" -o "$out_dir" --markdown "$out_dir/tables.md" \
    "${reports[@]}" || worst=2
if ((update_docs)); then
    "$python" "$repo/benchmarks/plot_results.py" -o "$repo/docs/img" \
        --update-doc "$repo/docs/benchmarks.md" "${reports[@]}" || worst=2
fi
echo "done: exit $worst" | tee -a "$log" >&2
exit $worst
