#!/usr/bin/python3
"""A trial of a one-pass scale rule for cnc: the radius of curvature and the length over which H varies.

For a shape with a known H (sphere, torus R = 1, r = 0.4, the Goursat surface of E3) at ρ voxels
across its smallest radius of curvature, computes cnc with the II normals at one length
ℓ_j = L 2^(-j/4), j = 0..11, for the whole surface (as bench/lepski_trial.py), then takes at each
surfel the level of ℓ(s) = min(L, ρ̂(s), a V(s)), rounded up to a level and at least 2 grid steps:
ρ̂ the radius of curvature of the local-scale normals (Python curvature_radii()), and
V = (1 / ρ̂) / |∇Ĥ_0| the length over which Ĥ_0 (cnc at L) changes by the curvature's own size,
its gradient fitted over the centroids within 4 grid steps in the tangent plane of n̂. Prints the
mean |Ĥ - H| / mean |H| of each level and of the rule for a few a. Results go to
doc/benchmarks.md ("Local scales: the curvature's variation").

usage: PYTHONPATH=build/python bench/variation_trial.py SHAPE RHO
"""
import os
import sys
import warnings

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dlap  # noqa: E402
from lepski_trial import levels_of, trial_shape  # noqa: E402


def tangent_gradient_norm(c, n, f, r):
    """|∇f| at each centroid: f ≈ a + g · P(x - c) fitted by least squares within r."""
    tree = cKDTree(c)
    out = np.zeros(len(c))
    for i, near in enumerate(tree.query_ball_point(c, r)):
        d = c[near] - c[i]
        d = d - np.outer(d @ n[i], n[i])
        coef, *_ = np.linalg.lstsq(np.c_[np.ones(len(near)), d], f[near], rcond=None)
        out[i] = np.linalg.norm(coef[1:])
    return out


def level_of(ell, L, h, J):
    ell = np.maximum(ell, min(L, 2 * h))
    return np.clip(np.floor(-4 * np.log2(ell / L) + 1e-9), 0, J - 1).astype(int)


def main():
    warnings.simplefilter("ignore")
    name, rho = sys.argv[1], int(sys.argv[2])
    h, params, truth = trial_shape(name, rho)
    one = dlap.DigitalSurface.from_shape(name, h=h, params=params, length_scale="global")
    n = np.asarray(one.normals("ii"))
    L, c = one.length_scale, one.centroids()
    local = dlap.DigitalSurface.from_shape(name, h=h, params=params)
    local.normals("ii")
    rho_hat = np.asarray(local.curvature_radii())
    H = truth(c)
    J = 12
    Hk = levels_of(name, h, params, [L * 2 ** (-j / 4) for j in range(J)])
    err = lambda x: 100 * np.mean(np.abs(x - H)) / np.mean(np.abs(H))
    print(f"{name} at {rho} voxels (L = {L / h:.1f} voxels), cnc at L 2^(-j/4), j = 0..{J - 1}: " +
          " ".join(f"{err(x):.1f}" for x in Hk) + " %")
    V = (1 / rho_hat) / np.maximum(tangent_gradient_norm(c, n, Hk[0], 4 * h), 1e-300)
    every = np.arange(len(H))
    j = level_of(np.minimum(L, rho_hat), L, h, J)
    print(f"  ρ̂ alone: {err(Hk[j, every]):.2f} %, mean level {j.mean():.2f}")
    for a in (0.5, 1.0, 2.0, 4.0):
        j = level_of(np.minimum(L, np.minimum(rho_hat, a * V)), L, h, J)
        print(f"  a = {a}: {err(Hk[j, every]):.2f} %, mean level {j.mean():.2f}, at L {100 * np.mean(j == 0):.0f} %")


if __name__ == "__main__":
    main()
