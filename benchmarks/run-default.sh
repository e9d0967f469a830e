#!/usr/bin/env bash
# What `make bench` runs: kdpack-bench on its built-in procedural scene, all workloads,
# engines and modes, with the JSON report next to the binary.
#   bash benchmarks/run-default.sh <build dir> [extra kdpack-bench options...]
# Exits with kdpack-bench's status (non-zero when kdpack and Embree disagree), and fails
# loudly when the binary was not built.
set -euo pipefail

if [[ $# -lt 1 ]]; then
    echo "usage: $0 <build dir> [kdpack-bench options...]" >&2
    exit 2
fi
build_dir=$1
shift
bench="$build_dir/benchmarks/kdpack-bench"
if [[ ! -x "$bench" ]]; then
    echo "error: $bench not found or not executable." >&2
    echo "       Build it first: cmake --build $build_dir --target kdpack-bench" >&2
    echo "       (configure with -DKDPACK_BUILD_BENCHMARKS=ON -DKDPACK_WITH_EMBREE=ON)" >&2
    exit 1
fi

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n1), $(nproc) CPUs," \
     "load: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
json="$build_dir/benchmarks/kdpack-bench-default.json"
set -x
"$bench" --json "$json" "$@"
