#!/usr/bin/python3
"""Accuracy of the default parameters (scale_rules.h) over shapes and sizes, with the dlap tool.

For each shape at a size of ρ voxels (ρ: its smallest radius of curvature in voxels: the unit
sphere's radius, the torus's tube radius 0.4, about 2.5 for the Goursat surface), runs
`dlap curvature` with every estimator at the default parameters (--length-scale auto) and with
the article's rules (--length-scale article --radius-k 2; lh with c = 0.5, the former curvature
default),
and prints the mean |Ĥ - H| / mean |H| of each. With --spectrum, also λ1 of the sphere (L_h,
default t) against -2. Results go to doc/manual.md ("Choosing parameters") and
doc/benchmarks.md.

usage: bench/default_parameters.py DLAP [--sizes 8,16,32] [--shapes sphere,torus,goursat] [--spectrum]
"""
import argparse
import json
import subprocess
import sys

SMALLEST_RADIUS = {"sphere": 1.0, "torus": 0.4, "goursat": 2.5, "ellipsoid": 0.5}
ESTIMATORS = ["lh", "ii", "cnc", "icnc"]


def run(dlap, args):
    out = subprocess.run([dlap] + args + ["--json", "-q"], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"dlap {' '.join(args)} failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dlap")
    p.add_argument("--sizes", default="8,16,32")
    p.add_argument("--shapes", default="sphere,torus,goursat")
    p.add_argument("--spectrum", action="store_true")
    a = p.parse_args()
    print("| shape | ρ (voxels) | surfels | L/h | " + " | ".join(f"{e} default / article" for e in ESTIMATORS) + " | seconds (default) |")
    print("|---|---|---|---|" + "---|" * len(ESTIMATORS) + "---|")
    for shape in a.shapes.split(","):
        for rho in [int(s) for s in a.sizes.split(",")]:
            h = SMALLEST_RADIUS[shape] / rho
            cells, seconds, surfels, scale = [], 0.0, 0, 0.0
            for e in ESTIMATORS:
                base = ["curvature", "--shape", shape, "--h", repr(h), "--estimator", e]
                d = run(a.dlap, base)
                article = run(a.dlap, base + ["--length-scale", "article", "--radius-k", "2"] + (["--c", "0.5"] if e == "lh" else []))
                cells.append(f"{100 * d['relative_mean_error']:.2f} / {100 * article['relative_mean_error']:.2f} %")
                seconds += d["seconds"]
                surfels, scale = d["surfels"], d["length_scale"] / h
            print(f"| {shape} | {rho} | {surfels} | {scale:.1f} | " + " | ".join(cells) + f" | {seconds:.1f} |")
            sys.stdout.flush()
    if a.spectrum:
        print("\n| sphere ρ | t (unit sphere) | λ1 / -2 (mean of the first three) | seconds |")
        print("|---|---|---|---|")
        for rho in [int(s) for s in a.sizes.split(",")]:
            d = run(a.dlap, ["spectrum", "--shape", "sphere", "--h", repr(1.0 / rho), "--count", "4"])
            l1 = sum(d["eigenvalues"][1:4]) / 3
            print(f"| {rho} | {d['t']:.4f} | {l1 / -2:.4f} | {d['seconds']:.1f} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
