#!/usr/bin/python3
"""Local scales against one length L, with the dlap tool, on shapes with a known H.

For each shape at a size of ρ voxels (its smallest radius of curvature: the unit sphere's
radius, the torus's tube radius 0.4, about 2.5 for the Goursat surface), runs `dlap curvature`
with every estimator at the defaults (--length-scale auto: local scales) and with one L
(--length-scale global), and prints the mean |Ĥ - H| / mean |H| of each, the distribution of the
local length ℓ (in units of L) and the seconds of the normals and the estimate. Results go to
doc/benchmarks.md ("Local scales").

usage: bench/local_scales.py DLAP [--sizes 8,16,32] [--shapes sphere,torus,goursat] [--estimators cnc,icnc,ii,lh]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from default_parameters import SMALLEST_RADIUS, run  # noqa: E402  (the same shapes and runs)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dlap")
    p.add_argument("--sizes", default="8,16,32")
    p.add_argument("--shapes", default="sphere,torus,goursat")
    p.add_argument("--estimators", default="cnc,icnc,ii,lh")
    a = p.parse_args()
    estimators = a.estimators.split(",")
    print("| shape | ρ (voxels) | surfels | ℓ/L least / median, reduced | " +
          " | ".join(f"{e} local / global" for e in estimators) + " | seconds local / global |")
    print("|---|---|---|---|" + "---|" * len(estimators) + "---|")
    for shape in a.shapes.split(","):
        for rho in [int(s) for s in a.sizes.split(",")]:
            h = SMALLEST_RADIUS[shape] / rho
            cells, seconds, scales = [], [0.0, 0.0], ""
            for e in estimators:
                base = ["curvature", "--shape", shape, "--h", repr(h), "--estimator", e]
                local, one = run(a.dlap, base), run(a.dlap, base + ["--length-scale", "global"])
                cells.append(f"{100 * local['relative_mean_error']:.2f} / {100 * one['relative_mean_error']:.2f} %")
                seconds[0] += local["seconds"] + local.get("normals_seconds", 0.0)
                seconds[1] += one["seconds"] + one.get("normals_seconds", 0.0)
                ls = local.get("local_length_scales")
                if ls and not scales:
                    L = local["length_scale"]
                    scales = (f"{ls['least'] / L:.3f} / {ls['median'] / L:.3f}, "
                              f"{100 * ls['reduced_surfels'] / local['surfels']:.1f} %")
            print(f"| {shape} | {rho} | {local['surfels']} | {scales} | " + " | ".join(cells) +
                  f" | {seconds[0]:.1f} / {seconds[1]:.1f} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
