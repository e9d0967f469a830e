#!/usr/bin/env bash
# Renders docs/gallery.md's pictures: AO + point light and the kd-tree step heat map of the
# built-in scene and every shared scene, 512 x 512, into docs/img/.
# Usage: examples/render/gallery.sh BUILD_DIR STATS_BUILD_DIR
#   BUILD_DIR        a normal build (cmake -S . -B build)
#   STATS_BUILD_DIR  a build with -DKDPACK_STATS=ON (for --debug steps)
set -euo pipefail
build=${1:?usage: gallery.sh BUILD_DIR STATS_BUILD_DIR}
stats=${2:?usage: gallery.sh BUILD_DIR STATS_BUILD_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
scenes=${KDPACK_SCENES_DIR:-$root/../shared/scenes/ply}
out=$root/docs/img
mkdir -p "$out"

render() { # name, scene arguments...
    local name=$1; shift
    "$build/examples/kdpack-render" "$@" -o "$out/$name-ao.png" --spp 4 --ao-samples 16 --no-progress
    "$stats/examples/kdpack-render" "$@" -o "$out/$name-steps.png" --debug steps --no-progress
}

render default
for f in "$scenes"/*.ply.gz; do
    render "$(basename "$f" .ply.gz)" --scene "$f"
done
