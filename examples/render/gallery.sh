#!/usr/bin/env bash
# Renders docs/gallery.md's pictures into docs/img/: for the built-in scene and every shared
# scene, AO + point light (--mode ao) and the kd-tree step heat map at 512 x 512; for a few
# shared scenes and one two-geometry scene, a path-traced image at 384 x 384. Then recompresses
# them losslessly (python3-pil) to keep the repository small.
# Usage: examples/render/gallery.sh BUILD_DIR   (a Release build with kdpack-render)
set -euo pipefail
build=${1:?usage: gallery.sh BUILD_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
scenes=${KDPACK_SCENES_DIR:-$root/../shared/scenes/ply}
out=$root/docs/img
render=$build/examples/kdpack-render
mkdir -p "$out"

render() { # name, scene arguments...
    local name=$1; shift
    "$render" "$@" -o "$out/$name-ao.png" --mode ao --spp 4 --ao-samples 16 --no-progress
    "$render" "$@" -o "$out/$name-steps.png" --debug steps --no-progress
}

path_trace() { # name, scene arguments...
    local name=$1; shift
    "$render" "$@" -o "$out/$name-path.png" --width 384 --height 384 --spp 64 --bounces 3 \
        --no-progress
}

render default
for f in "$scenes"/*.ply.gz; do
    render "$(basename "$f" .ply.gz)" --scene "$f"
done
for name in bunny cornell_box sponza-dabrovic conference sibenik; do
    path_trace "$name" --scene "$scenes/$name.ply.gz"
done
# Two geometries (grey levels by geom_id), an unknown scene to the camera table: the fallback
# view frames the union of their bounds.
path_trace bunny+dragon_res3 --scene "$scenes/bunny.ply.gz" --scene "$scenes/dragon_res3.ply.gz"

# Lossless recompression: the step maps have at most 33 colours (32 bands and black), so a
# palette PNG holds them exactly (about a third of the size); the grey renders only get
# zlib's best effort. An image with more colours than a palette holds is left as it is.
/usr/bin/python3 - "$out"/*-ao.png "$out"/*-steps.png "$out"/*-path.png <<'PY'
import sys
from PIL import Image
for path in sys.argv[1:]:
    image = Image.open(path)
    image.load()
    if image.mode == "RGB" and image.getcolors(256) is not None:
        image = image.convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
    image.save(path, optimize=True)
PY
