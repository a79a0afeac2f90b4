#!/usr/bin/python3
"""A trial of Lepski's rule for the scale of cnc, against one L and against local scales.

For a shape with a known H (sphere, torus R = 1, r = 0.4, the Goursat surface of E3) at ρ voxels
across its smallest radius of curvature, computes cnc with the II normals at one length
ℓ_j = L 2^(-j/4), j = 0..8, for the whole surface (--length-scale ℓ_j), and the same on a sphere of
radius L at the same h, whose spread σ_j of Ĥ_j - 1/L is taken as the noise of level j. Lepski's
rule takes at each surfel the largest ℓ_j whose Ĥ_j agrees with every smaller level's within
τ (σ_j + σ_k). Prints the mean |Ĥ - H| / mean |H| of each level and of the rule for a few τ.
Results go to doc/benchmarks.md ("Local scales", the next step).

usage: PYTHONPATH=build/python bench/lepski_trial.py SHAPE RHO
"""
import os
import sys
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dlap  # noqa: E402
from default_parameters import SMALLEST_RADIUS  # noqa: E402

GOURSAT = (0.03, -2.0, -8.0)  # a (x⁴ + y⁴ + z⁴) + b (x² + y² + z²) + c, dlap's default


def goursat_truth(c):
    """H at the projection of each centroid on the Goursat surface (Newton along the gradient)."""
    a, b, k = GOURSAT
    f = lambda p: a * np.sum(p ** 4, 1) + b * np.sum(p ** 2, 1) + k
    g = lambda p: 4 * a * p ** 3 + 2 * b * p
    q = c.copy()
    for _ in range(20):
        d = g(q)
        q = q - (f(q) / np.sum(d * d, 1))[:, None] * d
    grad = g(q)
    norm = np.linalg.norm(grad, axis=1)
    n = grad / norm[:, None]
    hess = 12 * a * q ** 2 + 2 * b  # diagonal
    # H = (trace(P Hess P) / |∇F|) / 2 with P the tangent projection.
    trace = np.sum(hess, 1) - np.sum(hess * n * n, 1)
    return 0.5 * trace / norm


def torus_truth(c, R=1.0, r=0.4):
    rc = np.hypot(c[:, 0], c[:, 1])
    ct = (rc - R) / np.hypot(rc - R, c[:, 2])
    return (R + 2 * r * ct) / (2 * r * (R + r * ct))


def trial_shape(name, rho):
    """h, the shape's parameters and its true H at centroids, for a shape ρ voxels across its
    smallest radius of curvature (bench/default_parameters.py's table)."""
    params = {"torus": [1.0, 0.4]}.get(name, [])
    truth = {"sphere": lambda c: np.ones(len(c)), "torus": torus_truth, "goursat": goursat_truth}[name]
    return SMALLEST_RADIUS[name] / rho, params, truth


def levels_of(name, h, params, levels):
    out = []
    for length in levels:
        s = dlap.DigitalSurface.from_shape(name, h=h, params=params, length_scale=length)
        s.normals("ii")
        out.append(s.mean_curvature("cnc"))
    return np.array(out)


def main():
    warnings.simplefilter("ignore")
    name, rho = sys.argv[1], int(sys.argv[2])
    h, params, truth = trial_shape(name, rho)
    base = dlap.DigitalSurface.from_shape(name, h=h, params=params, length_scale="global")
    L, c = base.length_scale, base.centroids()
    H = truth(c)
    J = 9
    levels = [L * 2 ** (-j / 4) for j in range(J)]
    Hk = levels_of(name, h, params, levels)
    sigma = np.array([np.std(x - 1 / L) for x in levels_of("sphere", h, [L], levels)])
    err = lambda x: 100 * np.mean(np.abs(x - H)) / np.mean(np.abs(H))
    print(f"{name} at {rho} voxels, cnc at one length L 2^(-j/4), j = 0..8: " + " ".join(f"{err(x):.1f}" for x in Hk) + " %")
    n = len(H)
    for tau in (1.0, 2.0, 3.0, 4.0):
        chosen, undecided = np.full(n, J - 1), np.ones(n, bool)
        for j in range(J - 1):
            agree = np.ones(n, bool)
            for k in range(j + 1, J):
                agree &= np.abs(Hk[j] - Hk[k]) <= tau * (sigma[j] + sigma[k])
            take = agree & undecided
            chosen[take], undecided = j, undecided & ~take
        print(f"  τ = {tau}: {err(Hk[chosen, np.arange(n)]):.2f} %, mean level {np.mean(chosen):.2f}")


if __name__ == "__main__":
    main()
