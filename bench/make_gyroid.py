#!/usr/bin/python3
"""A porous test volume for the large-scale benchmarks: a gyroid sheet.

Writes an N^3 uint8 image (255 inside, 0 outside) of the sheet
|sin x cos y + sin y cos z + sin z cos x| <= THICKNESS, x = 2 pi i / PERIOD at voxel i, as a
detached NRRD header FILE.nhdr and its payload FILE.raw, one z slice at a time (memory stays at
a few slices whatever N is). It is triply periodic, so every size has the same local geometry:
the number of surfels grows as N^3 / PERIOD (2.49e6 at N = 256, 19.4e6 at N = 512 with the
defaults) and its pores are PERIOD / 2 voxels wide.

usage: bench/make_gyroid.py FILE.nhdr [--size 256] [--period 64] [--thickness 0.6]
then:  dlap curvature --input FILE.nhdr --estimator lh --length-scale article --radius-k 6 --t 4vox2 --json
       (R = 6 voxels, t = 4 voxel²; under DLAP_MEMORY_LIMIT=2G a 512³ volume is computed in slabs)
"""
import argparse
import os
import sys

import numpy as np


def main():
    p = argparse.ArgumentParser()
    p.add_argument("header", help="output .nhdr (the payload goes beside it, .raw)")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--period", type=float, default=64.0)
    p.add_argument("--thickness", type=float, default=0.6)
    a = p.parse_args()
    if not a.header.endswith(".nhdr"):
        sys.exit("the output must be a .nhdr file")
    if a.size < 2 or a.period <= 0:
        sys.exit("--size must be at least 2 and --period positive")
    raw = a.header[:-5] + ".raw"
    k = 2.0 * np.pi / a.period
    axis = np.arange(a.size) * k
    x, y = np.meshgrid(axis, axis, indexing="xy")  # x along the fastest axis, as NRRD stores it
    sx, cx, sy, cy = np.sin(x), np.cos(x), np.sin(y), np.cos(y)
    with open(raw + ".part", "wb") as out:
        for i in range(a.size):
            z = axis[i]
            g = sx * cy + sy * np.cos(z) + np.sin(z) * cx
            out.write(np.where(np.abs(g) <= a.thickness, 255, 0).astype(np.uint8).tobytes())
    os.replace(raw + ".part", raw)
    with open(a.header, "w") as h:
        h.write("NRRD0004\n")
        h.write(f"# gyroid sheet, period {a.period} voxels, |g| <= {a.thickness} (bench/make_gyroid.py)\n")
        h.write("type: uint8\ndimension: 3\n")
        h.write(f"sizes: {a.size} {a.size} {a.size}\n")
        h.write("spacings: 1 1 1\nencoding: raw\n")
        h.write(f"data file: {os.path.basename(raw)}\n")


if __name__ == "__main__":
    main()
