"""Tutorial (Python): mean curvature of a porous sample built with numpy.

A 128 µm cube of solid sampled with 2 µm voxels holds eight spherical pores of radius 20 µm.
The pore walls are concave seen from the solid: their mean curvature is H = -1/r =
-0.05 µm⁻¹ (outward normals of the solid point into the pores), and the cube's faces are flat
(H = 0). We build the voxels with numpy, compute H with two estimators, and plot the histogram.
It also shows when a default is not enough: a kernel wider than the features averages across them.

    /usr/bin/python3 porous_curvature.py [--out DIR]

Everything is in micrometres because the voxel size is given in micrometres: lengths in µm,
areas in µm², H in µm⁻¹.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dlap  # noqa: E402

VOXEL = 2.0     # µm
SIDE = 64       # voxels per side of the cube
PORE = 10       # pore radius, voxels (20 µm)


def porous_cube():
    """The solid as a boolean array indexed [x, y, z], with one voxel of air around it."""
    i, j, k = np.mgrid[0:SIDE, 0:SIDE, 0:SIDE]
    solid = np.ones((SIDE, SIDE, SIDE), dtype=bool)
    centres = [(a, b, c) for a in (16, 48) for b in (16, 48) for c in (16, 48)]
    for a, b, c in centres:
        solid &= (i - a) ** 2 + (j - b) ** 2 + (k - c) ** 2 > PORE**2
    return np.pad(solid, 1), np.array(centres) + 1  # centres in the padded array


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=".", help="folder for porous_curvature.png and porous.ply")
    args = parser.parse_args()

    # 1. The voxels and their digital surface, in micrometres.
    solid, centres = porous_cube()
    s = dlap.DigitalSurface(solid, spacing=VOXEL)
    print(f"{s.number_of_surfels} surfels, voxel size {s.h} µm, length scale L = {s.length_scale:.1f} µm")

    # 2. Normals (Integral Invariants, default radius) and the measures μ, then H by the
    #    corrected normal current (cnc) and by the heat-kernel operator (lh). The defaults follow
    #    the sample's length scale L = 3V/A; lh's kernel then has σ = √(2t) ≈ 23 µm, wider than
    #    the pores and than the 12 µm of solid between a pore and the cube's face, and it averages
    #    across them. A kernel chosen from the feature size, σ = 4 µm (t = σ²/2 = 8 µm², a length
    #    squared in µm² like every t here), resolves them.
    s.normals("ii")
    H_cnc = s.mean_curvature("cnc")
    H_lh_default = s.mean_curvature("lh")
    print(f"default lh time t = {s.heat_kernel_time():.0f} µm²")
    H_lh = s.mean_curvature("lh", t=8.0)

    # 3. Which surfels are pore walls: those near a pore centre (the others are the cube's faces).
    c = s.centroids() / VOXEL
    distance = np.min(np.linalg.norm(c[:, None, :] - centres[None, :, :], axis=2), axis=1)
    wall = distance < PORE + 2
    truth = -1.0 / (PORE * VOXEL)
    for name, H in (("cnc", H_cnc), ("lh, default t", H_lh_default), ("lh, t = 8 µm²", H_lh)):
        print(f"{name}: median H on the pore walls {np.median(H[wall]):.4f} µm⁻¹ (exact {truth:.4f}), "
              f"on the faces {np.median(H[~wall]):.4f} µm⁻¹ (exact 0)")

    # 4. The histogram of H over the area (weights μ: each surfel counts by its area).
    mu = s.measures()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    bins = np.linspace(-0.12, 0.06, 90)
    ax.hist(H_cnc, bins=bins, weights=mu, alpha=0.6, label="cnc")
    ax.hist(H_lh, bins=bins, weights=mu, alpha=0.6, label="lh, t = 8 µm²")
    ax.hist(H_lh_default, bins=bins, weights=mu, histtype="step", color="gray", label="lh, default t")
    ax.axvline(truth, color="k", ls="--", lw=1, label="-1/r (pore walls)")
    ax.set_xlabel("mean curvature H (µm⁻¹)")
    ax.set_ylabel("area (µm²)")
    ax.legend()
    fig.tight_layout()
    picture = os.path.join(args.out, "porous_curvature.png")
    fig.savefig(picture, dpi=120)

    # 5. The surface with both estimates, for MeshLab or ParaView.
    mesh = os.path.join(args.out, "porous.ply")
    s.write(mesh, H_cnc=H_cnc, H_lh=H_lh, pore_wall=wall.astype(float))
    print(f"wrote {picture} and {mesh}")

    # The pore walls' median H is -1/r within 5 % for cnc and for lh at the feature's t.
    ok = all(abs(np.median(H[wall]) / truth - 1) < 0.05 for H in (H_cnc, H_lh))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
