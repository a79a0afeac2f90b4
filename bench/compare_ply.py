#!/usr/bin/python3
"""Compares two binary PLY files of dlap face by face (issue #20: slabs, ranks, the whole volume).

Reads both files' vertices and faces (numpy, no dlap code) and prints, as JSON: whether the
vertex and face counts, the vertex coordinates and the faces' vertex numbers are equal, and for
each face property the largest difference and the largest magnitude. Exit status 0 when the
meshes are equal and every property differs by at most --tolerance times its largest magnitude.

usage: bench/compare_ply.py A.ply B.ply [--tolerance 1e-12]
"""
import argparse
import json
import sys

import numpy as np

TYPES = {"char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4", "uint": "<u4",
         "float": "<f4", "double": "<f8"}


def read(path):
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        if "format binary_little_endian 1.0" not in header:
            sys.exit(f"{path}: not a binary little-endian PLY")
        elements, current = [], None
        for line in header:
            words = line.split()
            if words[:1] == ["element"]:
                current = {"name": words[1], "count": int(words[2]), "fields": []}
                elements.append(current)
            elif words[:1] == ["property"]:
                if words[1] == "list":  # quads: uchar 4, then 4 ints
                    current["fields"] += [("n", "u1")] + [(f"v{k}", TYPES[words[3]]) for k in range(4)]
                else:
                    current["fields"].append((words[2], TYPES[words[1]]))
        data = {}
        for e in elements:
            data[e["name"]] = np.fromfile(f, dtype=np.dtype(e["fields"]), count=e["count"])
        if f.read(1):
            sys.exit(f"{path}: longer than its header says")
    return data


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--tolerance", type=float, default=1e-12)
    args = p.parse_args()
    a, b = read(args.a), read(args.b)
    va, vb, fa, fb = a["vertex"], b["vertex"], a["face"], b["face"]
    report = {"vertices": [len(va), len(vb)], "faces": [len(fa), len(fb)]}
    same_counts = len(va) == len(vb) and len(fa) == len(fb)
    report["same_vertices"] = bool(same_counts and all(np.array_equal(va[k], vb[k]) for k in ("x", "y", "z")))
    report["same_faces"] = bool(same_counts and all(np.array_equal(fa[f"v{k}"], fb[f"v{k}"]) for k in range(4)))
    ok = report["same_vertices"] and report["same_faces"]
    props = {}
    for name in fa.dtype.names:
        if name == "n" or name.startswith("v") and name[1:].isdigit():
            continue
        if name not in fb.dtype.names or not same_counts:
            props[name] = None
            ok = False
            continue
        diff = float(np.max(np.abs(fa[name] - fb[name]))) if len(fa) else 0.0
        largest = float(np.max(np.abs(fa[name]))) if len(fa) else 0.0
        props[name] = {"max_difference": diff, "max_magnitude": largest,
                       "relative": diff / largest if largest > 0 else diff}
        ok = ok and diff <= args.tolerance * largest
    report["face_properties"] = props
    report["equal_within_tolerance"] = bool(ok)
    print(json.dumps(report, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
