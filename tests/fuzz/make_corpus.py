#!/usr/bin/env python3
"""Writes the committed seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/).

Small valid files of every format and variant the loaders read, so that libFuzzer starts
from inputs that reach the parsers' deep paths. Deterministic: rerunning gives the same bytes.

The saved trees of fuzz_scene_load are written by the library itself (kdpack-build-stats
--save), so they are only rewritten when its path is given; rerun with it whenever the format
version changes (docs/data_layout.md, "Saved trees"):
    python3 tests/fuzz/make_corpus.py --build-stats build/benchmarks/kdpack-build-stats
"""
import argparse
import base64
import gzip
import json
import pathlib
import random
import struct
import subprocess
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent / "corpus"

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
TRIS = [(q[0], q[i], q[i + 1]) for q in CUBE_Q for i in (1, 2)]


def ply(fmt, extra_props=False, index_name="vertex_indices"):
    props = "property float x\nproperty float y\nproperty float z\n"
    if extra_props:
        props += "property float nx\nproperty uchar red\n"
    head = (f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex {len(CUBE_V)}\n{props}"
            f"element face {len(CUBE_Q)}\nproperty list uchar int {index_name}\nend_header\n")
    if fmt == "ascii":
        body = ""
        for v in CUBE_V:
            body += " ".join(str(c) for c in v) + (" 0.5 255" if extra_props else "") + "\n"
        for q in CUBE_Q:
            body += "4 " + " ".join(str(i) for i in q) + "\n"
        return head.encode() + body.encode()
    e = "<" if fmt == "binary_little_endian" else ">"
    body = b""
    for v in CUBE_V:
        body += struct.pack(e + "3f", *v)
        if extra_props:
            body += struct.pack(e + "fB", 0.5, 255)
    for q in CUBE_Q:
        body += struct.pack(e + "B4i", 4, *q)
    return head.encode() + body


def off(keyword="OFF"):
    lines = [keyword, "# seed", f"{len(CUBE_V)} {len(CUBE_Q)} 0"]
    for v in CUBE_V:
        extra = " 0 0 1" if "N" in keyword else ""
        extra += " 1 0 0 1" if "C" in keyword else ""
        lines.append(" ".join(str(c) for c in v) + extra)
    for q in CUBE_Q:
        lines.append("4 " + " ".join(str(i) for i in q))
    return ("\n".join(lines) + "\n").encode()


def obj(style):
    s = "# seed\nmtllib none.mtl\no cube\n"
    s += "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V)
    if style == "full":
        s += "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng side\nusemtl a\n"
        s += "".join("f " + " ".join(f"{i + 1}/{1 + k % 3}/1" for k, i in enumerate(q)) + "\n"
                     for q in CUBE_Q)
    elif style == "negative":
        s += "".join("f " + " ".join(str(i - len(CUBE_V)) for i in q) + "\n" for q in CUBE_Q)
    else:
        s += "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in CUBE_Q)
        s += "o second\nv 2 0 0\nv 3 0 0\nv 2 1 0\nf 9 10 11\n"
    return s.encode()


def gltf_parts(with_indices=True, transform=False):
    """The JSON document and binary buffer of the cube as one glTF mesh."""
    pos = b"".join(struct.pack("<3f", *v) for v in CUBE_V)
    idx = b"".join(struct.pack("<3H", *t) for t in TRIS) if with_indices else b""
    buf = pos + idx + b"\0" * (-(len(pos) + len(idx)) % 4)
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)}]
    accessors = [{"bufferView": 0, "componentType": 5126, "count": len(CUBE_V), "type": "VEC3",
                  "min": [0, 0, 0], "max": [1, 1, 1]}]
    prim = {"attributes": {"POSITION": 0}, "mode": 4}
    if with_indices:
        views.append({"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)})
        accessors.append({"bufferView": 1, "componentType": 5123, "count": 3 * len(TRIS),
                          "type": "SCALAR"})
        prim["indices"] = 1
    node = {"mesh": 0}
    if transform:
        node["translation"] = [1, 2, 3]
        node["scale"] = [2, 2, 2]
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [node],
           "meshes": [{"primitives": [prim]}], "buffers": [{"byteLength": len(buf)}],
           "bufferViews": views, "accessors": accessors}
    return doc, buf


def gltf(**kw):
    doc, buf = gltf_parts(**kw)
    doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                base64.b64encode(buf).decode())
    return json.dumps(doc).encode()


def glb(**kw):
    doc, buf = gltf_parts(**kw)
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    chunks = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(buf), 0x004E4942) + buf
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def scene_build_seeds():
    """Inputs of fuzz_scene_build (layout in fuzz_scene_build.cpp)."""
    rng = random.Random(7)
    seeds = {}
    lattice = bytearray([0, len(TRIS)])
    for t in TRIS:
        for i in t:
            lattice += bytes((4 * c) & 0xFF for c in CUBE_V[i])
    lattice += bytes((c & 0xFF) for c in (2, 2, -20, 0, 0, 8, 1, 3, 1, -4, 0, 0))
    seeds["cube_lattice"] = bytes(lattice)
    soup = bytearray([2 << 1, 40])
    soup += bytes(rng.randrange(256) for _ in range(9 * 40 + 6 * 8))
    seeds["random_soup_depth8"] = bytes(soup)
    # Triangles in the planes x = 0 and z = 1 and a pile at one point: split-plane cases.
    planar = bytearray([0, 4])
    for tri in (((0, 0, 0), (0, 8, 0), (0, 0, 8)), ((0, 0, 4), (0, 8, 4), (0, 8, 8)),
                ((0, 0, 4), (8, 0, 4), (0, 8, 4)), ((1, 1, 1), (1, 1, 1), (1, 1, 1))):
        for v in tri:
            planar += bytes(c & 0xFF for c in v)
    seeds["split_planes"] = bytes(planar)
    specials = [float("nan"), float("inf"), -float("inf"), 1e30, -1e30, 1e-40, 0.0, 1.0]
    raw = bytearray([1, 6])
    for k in range(6 * 9):
        raw += struct.pack("<f", specials[k % len(specials)] if k % 5 == 0 else rng.uniform(-2, 2))
    for k in range(4 * 6):
        raw += struct.pack("<f", rng.uniform(-3, 3))
    seeds["float_specials"] = bytes(raw)
    far = bytearray([1, 2])
    for v in ((1e6, 0, 0), (1e6 + 1, 0, 0), (1e6, 1, 0), (1e30, 0, 0), (0, 1e30, 0), (0, 0, 1e30)):
        far += struct.pack("<3f", *v)
    seeds["far_coordinates"] = bytes(far)
    seeds["strict_nan"] = bytes([16 | 1, 1]) + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, float("nan"), 0)
    return seeds


def scene_load_seeds(build_stats):
    """Inputs of fuzz_scene_load: trees of two small meshes, plain, watertight and shallow."""
    blocks = ROOT.parents[1] / "examples" / "data" / "blocks.obj"
    seeds = {}
    with tempfile.TemporaryDirectory() as tmp:
        cube = pathlib.Path(tmp) / "cube.obj"
        cube.write_bytes(obj("plain"))
        for name, mesh, extra in (("cube", cube, []), ("cube_watertight", cube, ["--watertight"]),
                                  ("blocks_depth4", blocks, ["--max-depth", "4"]),
                                  ("blocks_watertight", blocks, ["--watertight"])):
            out = pathlib.Path(tmp) / name
            subprocess.run([build_stats, str(mesh), "--save", str(out), *extra], check=True,
                           stdout=subprocess.DEVNULL)
            seeds[name] = out.read_bytes()
    return seeds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-stats", help="kdpack-build-stats, to write the saved trees")
    args = parser.parse_args()
    loaders = {
        "fuzz_ply": {"ascii": ply("ascii"), "ascii_extra": ply("ascii", True, "vertex_index"),
                     "binary_le": ply("binary_little_endian"),
                     "binary_be_extra": ply("binary_big_endian", True)},
        "fuzz_off": {"off": off("OFF"), "coff": off("COFF"), "cnoff": off("CNOFF")},
        "fuzz_obj": {"plain": obj("plain"), "full": obj("full"), "negative": obj("negative")},
        "fuzz_gltf": {"indexed": gltf(), "plain_transform": gltf(with_indices=False, transform=True)},
        "fuzz_glb": {"indexed": glb(), "plain_transform": glb(with_indices=False, transform=True)},
    }
    corpora = dict(loaders)
    # fuzz_gz: first byte = index of the inner format (fuzz_load_mesh.cpp kFormats), then gzip.
    order = ["fuzz_ply", "fuzz_off", "fuzz_obj", "fuzz_gltf", "fuzz_glb"]
    corpora["fuzz_gz"] = {f"{t[5:]}_{name}": bytes([order.index(t)]) + gzip.compress(data, 9, mtime=0)
                          for t in order for name, data in list(loaders[t].items())[:1]}
    # Hostile sizes: a header whose count the data cannot hold, and gzip'd headers followed by
    # 2 MiB of zeros (past the 1 MiB head, so the header's content bound decides).
    lie = ply("binary_little_endian").replace(b"element vertex 8", b"element vertex 1000000000")
    corpora["fuzz_ply"]["lying_count"] = lie
    zeros = bytes(2 << 20)
    corpora["fuzz_gz"]["ply_header_then_zeros"] = bytes([0]) + gzip.compress(
        ply("binary_little_endian").split(b"end_header\n")[0] + b"end_header\n" + zeros, 9, mtime=0)
    corpora["fuzz_gz"]["off_header_then_zeros"] = bytes([1]) + gzip.compress(
        b"OFF\n8 6 0\n" + zeros, 9, mtime=0)
    corpora["fuzz_scene_build"] = scene_build_seeds()
    if args.build_stats:
        corpora["fuzz_scene_load"] = scene_load_seeds(args.build_stats)
    for target, seeds in corpora.items():
        folder = ROOT / target
        folder.mkdir(parents=True, exist_ok=True)
        for name, data in seeds.items():
            (folder / name).write_bytes(data)


if __name__ == "__main__":
    main()
