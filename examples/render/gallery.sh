#!/usr/bin/env bash
# Renders docs/gallery.md's pictures: AO + point light and the kd-tree step heat map of the
# built-in scene and every shared scene, 512 x 512, into docs/img/, then recompresses them
# losslessly (python3-pil) to keep the repository small.
# Usage: examples/render/gallery.sh BUILD_DIR   (a Release build with kdpack-render)
set -euo pipefail
build=${1:?usage: gallery.sh BUILD_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
scenes=${KDPACK_SCENES_DIR:-$root/../shared/scenes/ply}
out=$root/docs/img
mkdir -p "$out"

render() { # name, scene arguments...
    local name=$1; shift
    "$build/examples/kdpack-render" "$@" -o "$out/$name-ao.png" --spp 4 --ao-samples 16 --no-progress
    "$build/examples/kdpack-render" "$@" -o "$out/$name-steps.png" --debug steps --no-progress
}

render default
for f in "$scenes"/*.ply.gz; do
    render "$(basename "$f" .ply.gz)" --scene "$f"
done

# Lossless recompression: the step maps have at most 33 colours (32 bands and black), so a
# palette PNG holds them exactly (about a third of the size); the grey AO images only get
# zlib's best effort. An image with more colours than a palette holds is left as it is.
/usr/bin/python3 - "$out"/*-ao.png "$out"/*-steps.png <<'EOF'
import sys
from PIL import Image
for path in sys.argv[1:]:
    image = Image.open(path)
    image.load()
    if image.mode == "RGB" and image.getcolors(256) is not None:
        image = image.convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
    image.save(path, optimize=True)
EOF
