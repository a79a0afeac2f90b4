#!/usr/bin/python3
"""How far parameter choices alone can take #14's accuracy and agreement targets.

Four measurements, results in doc/benchmarks.md ("What no parameter choice reaches"):

  grid    per-surfel Pearson correlation of Ĥ_{L_h} (t = f t0) with Ĥ_ICNC (radius g R0) on
          inputs without a truth, t0 and R0 the defaults: is lh/icnc >= 0.8 a matter of scales?
  lh      variants of lh at the default t0, against ICNC (correlation) and the truth where there
          is one (mean |Ĥ - H| / mean |H|): Richardson extrapolation over two or three times
          (y(t) = -n̂ · t L_h x = a + 2Ht + bt², the offset a removed), and a kernel gated by
          the normals, weight W (1 + n̂_s · n̂_r) / 2, which does not add the facing sheet.
  goursat mean relative error of every estimator on the Goursat surface against the length
          scale L of the default radii and times (3V/A, and 1/2, 1/4 of it).
  radii   L = 3V/A against the radius of curvature 1/|Ĥ_ICNC| at the 95th percentile (and the
          true smallest one where known): could a length from the curvature replace L?

usage: PYTHONPATH=build/python bench/parameter_limits.py grid|lh|radii INPUT...
       bench/parameter_limits.py goursat DLAP
INPUT: an image path, or sphere:ρ, torus:ρ, goursat:ρ (smallest radius of curvature ρ in
voxels: the unit sphere at h = 1/ρ, the torus R = 1, r = 0.4 at h = r/ρ, the Goursat at 2.5/ρ).
"""
import json
import subprocess
import sys

import numpy as np

STEP = {"sphere": lambda rho: 1 / rho, "torus": lambda rho: 0.4 / rho, "goursat": lambda rho: 2.5 / rho}


def goursat_mean_curvature(p, a=0.03, b=-2.0, c=-8.0):
    """H of F = a Σx⁴ + b Σx² + c at the point of F = 0 reached by Newton steps along ∇F."""
    x = p.copy()
    for _ in range(20):
        g = 4 * a * x**3 + 2 * b * x
        x -= ((a * np.sum(x**4, 1) + b * np.sum(x**2, 1) + c) / np.sum(g * g, 1))[:, None] * g
    g, hessian = 4 * a * x**3 + 2 * b * x, 12 * a * x**2 + 2 * b  # the Hessian is diagonal
    g2 = np.sum(g * g, 1)
    return (g2 * np.sum(hessian, 1) - np.sum(g * g * hessian, 1)) / (2 * g2**1.5)


def surface(name):
    import dlap
    from lh_time_scales import true_mean_curvature as torus_mean_curvature  # R = 1, r = 0.4
    if ":" not in name:
        return dlap.DigitalSurface.from_file(name), None
    shape, rho = name.split(":")
    h = STEP[shape](float(rho))
    s = dlap.DigitalSurface.from_shape(shape, h=h, **({"params": [1.0, 0.4]} if shape == "torus" else {}))
    x = s.centroids()
    truth = {"sphere": lambda: np.ones(len(x)), "torus": lambda: torus_mean_curvature(x),
             "goursat": lambda: goursat_mean_curvature(x)}[shape]()
    return s, truth


def grid(names):
    for name in names:
        s, _ = surface(name)
        s.normals("ii")
        _, lh = s.mean_curvature("lh", return_report=True)
        _, icnc = s.mean_curvature("icnc", return_report=True)
        H_lh = {f: s.mean_curvature("lh", t=f * lh["t"], kernel_coherence=False) for f in (0.25, 0.5, 1, 2)}
        H_icnc = {g: s.mean_curvature("icnc", radius=g * icnc["radius"]) for g in (0.5, 1, 1.5, 2, 3)}
        print(f"\n{name}: {len(s)} surfels, t0 = {lh['t'] / s.h**2:.1f} voxels², R0 = {icnc['radius'] / s.h:.1f} voxels")
        print("| t \\ R | " + " | ".join(f"{g:g} R0" for g in H_icnc) + " |")
        print("|---" * (len(H_icnc) + 1) + "|")
        for f, a in H_lh.items():
            print(f"| {f:g} t0 | " + " | ".join(f"{np.corrcoef(a, b)[0, 1]:.3f}" for b in H_icnc.values()) + " |")


def lh_variants(names):
    print("| input | surfels | plain t0 | two t (t0/8, t0/4) | three t (t0/8, t0/4, t0/2) | gated t0 | gated 2 t0 |")
    print("|---|---|---|---|---|---|---|")
    for name in names:
        s, truth = surface(name)
        n, x = s.normals("ii"), s.centroids()
        H_icnc = s.mean_curvature("icnc")
        plain, report = s.mean_curvature("lh", return_report=True)
        t0 = report["t"]

        def score(H):
            text = f"{np.corrcoef(H, H_icnc)[0, 1]:.3f}"
            return text if truth is None else f"{100 * np.mean(np.abs(H - truth)) / np.mean(np.abs(truth)):.1f} % ({text})"

        y = {f: -np.sum(n * (f * t0) * s.heat_laplacian(t=f * t0).apply(x), axis=1) for f in (0.125, 0.25, 0.5)}

        def extrapolated(factors):
            T = np.array(factors) * t0
            return np.linalg.solve(np.vander(T, len(T), increasing=True), np.stack([y[f] for f in factors]))[1] / 2

        def gated(t):
            # Σ W μ (1 + n̂_s·n̂_r)/2 (x_r - x_s) from products of x, n̂ and n̂ ⊗ x (one pass, 15 functions).
            L = s.heat_laplacian(t=t).apply(np.hstack([x, n, (n[:, :, None] * x[:, None, :]).reshape(-1, 9)]))
            G = np.einsum("sj,sjk->sk", n, L[:, 6:].reshape(-1, 3, 3)) - x * np.sum(n * L[:, 3:6], 1)[:, None]
            return -0.25 * np.sum(n * (L[:, :3] + G), 1)

        cells = [plain, extrapolated((0.125, 0.25)), extrapolated((0.125, 0.25, 0.5)), gated(t0), gated(2 * t0)]
        print(f"| {name.split('/')[-1]} | {len(x)} | " + " | ".join(score(H) for H in cells) + " |")
        sys.stdout.flush()


def radii(names):
    print("| input | 3V/A (voxels) | 1/|Ĥ_ICNC|, 95th percentile | true smallest 1/|H| |")
    print("|---|---|---|---|")
    for name in names:
        s, truth = surface(name)
        s.normals("ii")
        measured = 1 / np.percentile(np.abs(s.mean_curvature("icnc")), 95) / s.h
        true = "" if truth is None else f"{1 / np.max(np.abs(truth)) / s.h:.1f}"
        print(f"| {name.split('/')[-1]} | {s.length_scale / s.h:.1f} | {measured:.1f} | {true} |")


def goursat(dlap_cli):
    print("| ρ (voxels) | L | lh | ii | cnc | icnc |")
    print("|---|---|---|---|---|---|")
    for rho in (8, 16):
        h = STEP["goursat"](rho)
        info = json.loads(subprocess.run([dlap_cli, "curvature", "--shape", "goursat", "--h", str(h), "--estimator", "cnc",
                                          "--json", "-q"], capture_output=True, text=True, check=True).stdout)
        L = info["length_scale"] / h
        for share in (1, 0.5, 0.25):
            cells = []
            for e in ("lh", "ii", "cnc", "icnc"):
                out = subprocess.run([dlap_cli, "curvature", "--shape", "goursat", "--h", str(h), "--estimator", e,
                                      "--length-scale", f"{share * L}vox", "--json", "-q"],
                                     capture_output=True, text=True, check=True).stdout
                cells.append(f"{100 * json.loads(out)['relative_mean_error']:.1f} %")
            print(f"| {rho} | {share:g} × 3V/A = {share * L:.1f} voxels | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("grid", "lh", "radii", "goursat"):
        raise SystemExit(__doc__)
    {"grid": grid, "lh": lh_variants, "radii": radii, "goursat": lambda a: goursat(a[0])}[sys.argv[1]](sys.argv[2:])
