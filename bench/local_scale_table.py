#!/usr/bin/python3
"""cnc and icnc with the default local scales on shapes with a known H, ρ voxels across their
smallest radius of curvature: relative mean error, surfels whose ℓ is below L, seconds.

Runs `DLAP curvature --shape SHAPE --h H --estimator E` (defaults otherwise) for every shape and
size. Results go to doc/benchmarks.md ("Local scales: the feature radius"); give two builds to
set them side by side.

usage: bench/local_scale_table.py DLAP [DLAP_BEFORE] [--shapes sphere,torus,goursat,ellipsoid] [--sizes 8,16,32]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from default_parameters import SMALLEST_RADIUS, run  # noqa: E402


def row(dlap, shape, h, estimator):
    d = run(dlap, ["curvature", "--shape", shape, "--h", repr(h), "--estimator", estimator])
    return 100 * d["relative_mean_error"], d["local_length_scales"]["reduced_surfels"], d["surfels"], d["seconds"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dlap", nargs="+", help="one build, or two: after, before")
    p.add_argument("--shapes", default="sphere,torus,goursat,ellipsoid")
    p.add_argument("--sizes", default="8,16,32")
    a = p.parse_args()
    names = " / ".join(["after", "before"][: len(a.dlap)])
    print(f"| shape, ρ (voxels) | surfels | icnc ({names}) | cnc ({names}) | ℓ < L ({names}) | icnc seconds ({names}) |")
    print("|---|---|---|---|---|---|")
    for shape in a.shapes.split(","):
        for rho in [int(s) for s in a.sizes.split(",")]:
            h = SMALLEST_RADIUS[shape] / rho
            icnc = [row(d, shape, h, "icnc") for d in a.dlap]
            cnc = [row(d, shape, h, "cnc") for d in a.dlap]
            join = lambda xs, f: " / ".join(f(x) for x in xs)
            print(f"| {shape}, {rho} | {icnc[0][2]:,} | {join(icnc, lambda x: f'{x[0]:.2f} %')} | "
                  f"{join(cnc, lambda x: f'{x[0]:.2f} %')} | {join(icnc, lambda x: f'{100 * x[1] / x[2]:.1f} %')} | "
                  f"{join(icnc, lambda x: f'{x[3]:.2f}')} |", flush=True)


if __name__ == "__main__":
    main()
