#!/usr/bin/python3
"""Thin parts with a known answer: normals and mean curvature per sheet, for every estimator.

Generates phantoms (nothing stored) by Gauss digitization of shapes whose sheets are a few
voxels apart, at voxel size 1 (so every figure is in voxels) with a grid offset that breaks
the lattice's symmetries:
  - shell-W: a spherical shell of outer radius 24 and thickness W (outer sheet H = 1/24, inner
    sheet H = -1/(24 - W));
  - gap-G: a ball of radius 16 inside a shell from 16 + G to 24 (a thin outside: the ball's
    sheet H = 1/16 faces the shell's inner sheet H = -1/(16 + G) across G voxels);
  - torus-r: a torus of major radius 20 and tube radius r;
  - plate: a disc of thickness 3 with round holes of radius 5 (flat faces H = 0);
  - gyroid-sheet: |gyroid| <= w inside a ball, about 3 voxels thick.
For each phantom: the share of II normals with n̂ · n_s < 0 and of inward ones (ṡ + n̂ inside,
ṡ - n̂ outside), what the normals report (repairs), and for each estimator the mean
|Ĥ - H| / |H| on each sheet (mean |Ĥ| on flat sheets), with its Ĥ = 0 substitutions. Surfels
within `margin` voxels of an edge of the phantom (the plate's rim and holes, the gyroid's cut)
are left out of the sheets. Results go to doc/benchmarks.md ("Thin parts").

With --scans FILES, for inputs without a known answer: the share of n̂ · n_s < 0, the repairs,
cnc's and icnc's Ĥ = 0 substitutions, and the per-face correlations of cnc, lh, lh with the sheet
kernel and ii against icnc.

usage: PYTHONPATH=build/python bench/thin_parts.py [--phantoms shell-3,gap-2,...] [--estimators lh,ii,cnc,icnc]
       [--normal-repair off] [--scans FILE...]
"""
import argparse
import sys
import time
import warnings

import numpy as np

import dlap

OFFSET = np.array([0.173, 0.311, 0.237])  # voxel centres at integer + OFFSET: no symmetric ties


def grid(half):
    """Voxel centres of a cube of 2 half + 1 voxels a side, and the origin of voxel [0, 0, 0]."""
    r = np.arange(-half, half + 1, dtype=float)
    x, y, z = np.meshgrid(r + OFFSET[0], r + OFFSET[1], r + OFFSET[2], indexing="ij")
    return x, y, z, (x[0, 0, 0], y[0, 0, 0], z[0, 0, 0])


def shell(thickness):
    out, inner = 24.0, 24.0 - thickness
    x, y, z, origin = grid(27)
    r = np.sqrt(x * x + y * y + z * z)

    def sheets(c):
        rc = np.linalg.norm(c, axis=1)
        outer = rc > 0.5 * (out + inner)
        return np.where(outer, 0, 1), np.where(outer, 1 / out, -1 / inner)

    return (r <= out) & (r >= inner), origin, sheets, ["outer", "inner"]


def gap(width):
    ball, shell_in, shell_out = 16.0, 16.0 + width, 24.0
    x, y, z, origin = grid(27)
    r = np.sqrt(x * x + y * y + z * z)

    def sheets(c):
        rc = np.linalg.norm(c, axis=1)
        which = np.where(rc < 0.5 * (ball + shell_in), 0, np.where(rc < 0.5 * (shell_in + shell_out), 1, 2))
        return which, np.choose(which, [1 / ball, -1 / shell_in, 1 / shell_out])

    return (r <= ball) | ((r >= shell_in) & (r <= shell_out)), origin, sheets, ["ball", "shell inner", "shell outer"]


def torus(tube):
    major = 20.0
    x, y, z, origin = grid(int(major + tube) + 3)
    rho = np.sqrt(x * x + y * y)

    def sheets(c):
        rc = np.hypot(c[:, 0], c[:, 1])
        cos_theta = (rc - major) / np.maximum(np.hypot(rc - major, c[:, 2]), 1e-12)
        H = (major + 2 * tube * cos_theta) / (2 * tube * (major + tube * cos_theta))
        return np.zeros(len(c), dtype=int), H

    return (rho - major) ** 2 + z * z <= tube * tube, origin, sheets, ["tube"]


def plate():
    radius, hole, margin = 28.0, 5.0, 3.0
    centres = [(a, b) for a in (-12.0, 0.0, 12.0) for b in (-12.0, 0.0, 12.0)]
    x, y, z, origin = grid(31)
    inside = (np.hypot(x, y) <= radius) & (np.abs(z) <= 1.5)
    for a, b in centres:
        inside &= np.hypot(x - a, y - b) > hole

    def sheets(c):
        near_hole = np.min([np.hypot(c[:, 0] - a, c[:, 1] - b) for a, b in centres], axis=0) < hole + margin
        flat = (np.abs(np.abs(c[:, 2]) - 1.5) < 0.6) & ~near_hole & (np.hypot(c[:, 0], c[:, 1]) < radius - margin)
        return np.where(flat, 0, -1), np.zeros(len(c))

    return inside, origin, sheets, ["flat faces"]


def gyroid_value(p, period):
    k = 2 * np.pi / period
    a, b, c = k * p[..., 0], k * p[..., 1], k * p[..., 2]
    return np.sin(a) * np.cos(b) + np.sin(b) * np.cos(c) + np.sin(c) * np.cos(a)


def gyroid_sheet():
    period, w, ball = 32.0, 0.45, 26.0
    x, y, z, origin = grid(28)
    p = np.stack([x, y, z], axis=-1)
    inside = (np.abs(gyroid_value(p, period)) <= w) & (np.sqrt(x * x + y * y + z * z) <= ball)

    def level_set_curvature(q, level):
        """Projects q on g = level (Newton along the gradient) and returns ½ div(∇g/|∇g|) there."""
        e = 1e-3
        g = lambda v: gyroid_value(v, period)
        grad = lambda v: np.stack([(g(v + e * d) - g(v - e * d)) / (2 * e) for d in np.eye(3)], axis=-1)
        for _ in range(8):
            d = grad(q)
            q = q - ((g(q) - level) / np.sum(d * d, axis=-1))[:, None] * d
        unit = lambda v: grad(v) / np.linalg.norm(grad(v), axis=-1, keepdims=True)
        div = sum((unit(q + e * d)[:, i] - unit(q - e * d)[:, i]) / (2 * e) for i, d in enumerate(np.eye(3)))
        return 0.5 * div

    def sheets(c):
        values = gyroid_value(c, period)
        upper = values > 0  # the sheet g = +w, outward along +∇g; the sheet g = -w, along -∇g
        H = np.where(upper, level_set_curvature(c, w), -level_set_curvature(c, -w))
        keep = np.linalg.norm(c, axis=1) < ball - 6
        return np.where(keep, np.where(upper, 0, 1), -1), H

    return inside, origin, sheets, ["g = +w", "g = -w"]


PHANTOMS = {
    **{f"shell-{w}": (lambda w=w: shell(w)) for w in (2, 3, 4, 6)},
    **{f"gap-{g}": (lambda g=g: gap(g)) for g in (2, 3, 4)},
    **{f"torus-{r}": (lambda r=r: torus(r)) for r in (2, 3, 4)},
    "plate": plate,
    "gyroid-sheet": gyroid_sheet,
}


def inward_share(volume, origin, centroids, normals):
    """Share of surfels whose normal points into the object: ṡ + n̂ inside and ṡ - n̂ outside."""
    def inside(p):
        i = np.rint(p - np.array(origin)).astype(int)
        ok = np.all((i >= 0) & (i < np.array(volume.shape)), axis=1)
        result = np.zeros(len(p), dtype=bool)
        result[ok] = volume[i[ok, 0], i[ok, 1], i[ok, 2]]
        return result

    return np.mean(inside(centroids + normals) & ~inside(centroids - normals))


def own_normals(s):
    surfels = s.surfels
    trivial = np.zeros((len(surfels), 3))
    trivial[np.arange(len(surfels)), surfels[:, 3]] = surfels[:, 4]
    return trivial


def scans(paths, repair, local):
    """For each file: n̂ · n_s < 0, the repairs, and the per-face correlations of the estimators."""
    pairs = [("cnc", "icnc"), ("lh", "icnc"), ("lh-sheet", "icnc"), ("ii", "icnc")]
    print("| input | surfels | n̂·n_s < 0 | repairs: smaller ball / oriented / trivial | cnc zeros | icnc zeros | "
          + " | ".join(f"{a}–{b}" for a, b in pairs) + " | lh-sheet surfels |")
    print("|---|---|---|---|---|---|" + "---|" * len(pairs) + "---|")
    for path in paths:
        s = dlap.DigitalSurface.from_file(path)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            n = s.normals("ii", normal_repair=repair, local_scales=local)
            info = s.normals_info
            values, reports = {}, {}
            for e in ("cnc", "icnc", "lh", "ii"):
                values[e], reports[e] = s.mean_curvature(e, return_report=True)
            values["lh-sheet"], reports["lh-sheet"] = s.mean_curvature("lh", sheet_kernel=True, return_report=True)
        flipped = np.mean(np.sum(n * own_normals(s), axis=1) < 0)
        corr = [np.corrcoef(values[a], values[b])[0, 1] for a, b in pairs]
        print(f"| {path.split('/')[-1]} | {len(n)} | {100 * flipped:.2f} % | "
              f"{info['repaired']} / {info['oriented_by_trivial']} / {info['fallbacks']} | "
              f"{reports['cnc'].get('small_area_balls', 0) + reports['cnc'].get('degenerate_balls', 0)} | "
              f"{reports['icnc'].get('small_area_balls', 0) + reports['icnc'].get('degenerate_balls', 0)} | "
              + " | ".join(f"{c:.3f}" for c in corr) + f" | {reports['lh-sheet'].get('sheet_kernel_surfels', 0)} |", flush=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--phantoms", default=",".join(PHANTOMS))
    p.add_argument("--estimators", default="lh,lh-sheet,ii,cnc,icnc,jet")
    p.add_argument("--normal-repair", default="on", choices=["on", "off"], help="off: the II normals as before the repair")
    p.add_argument("--local-scales", default="on", choices=["on", "off"], help="off: one length L for the whole surface")
    p.add_argument("--scans", nargs="*", help="image or mesh files: correlations between estimators instead of phantoms")
    a = p.parse_args()
    if a.scans:
        return scans(a.scans, a.normal_repair == "on", a.local_scales == "on")
    estimators = a.estimators.split(",")
    print("| phantom | surfels | sheet | H (1/voxel) | n̂·n_s < 0 | inward | repairs: smaller ball / oriented / trivial | "
          + " | ".join(estimators) + " |")
    print("|---|---|---|---|---|---|---|" + "---|" * len(estimators))
    for name in a.phantoms.split(","):
        volume, origin, sheets, sheet_names = PHANTOMS[name]()
        s = dlap.DigitalSurface(volume, spacing=1.0, origin=origin)
        start = time.time()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            n = s.normals("ii", normal_repair=a.normal_repair == "on", local_scales=a.local_scales == "on")
        info = s.normals_info
        repairs = f"{info['repaired']} / {info['oriented_by_trivial']} / {info['fallbacks']}"
        surfels = s.surfels
        trivial = np.zeros((len(n), 3))
        trivial[np.arange(len(n)), surfels[:, 3]] = surfels[:, 4]
        c = s.centroids()
        flipped = np.mean(np.sum(n * trivial, axis=1) < 0)
        inward = inward_share(volume, origin, c, n)
        which, H = sheets(c)
        cells = {}
        for e in estimators:
            with warnings.catch_warnings(record=True):
                warnings.simplefilter("always")
                if e == "lh-sheet":  # lh with the kernel summed over the surfel's own sheet where incoherent
                    Hh, report = s.mean_curvature("lh", sheet_kernel=True, return_report=True)
                else:
                    Hh, report = s.mean_curvature(e, return_report=True)
            zeros = report.get("small_area_balls", 0)
            per_sheet = []
            for k in range(len(sheet_names)):
                m = which == k
                if np.all(H[m] == 0):
                    per_sheet.append(f"{np.mean(np.abs(Hh[m])):.4f}/vox")
                else:
                    per_sheet.append(f"{100 * np.mean(np.abs(Hh[m] - H[m]) / np.abs(H[m])):.1f} %")
            cells[e] = (per_sheet, zeros)
        for k, sheet in enumerate(sheet_names):
            m = which == k
            head = (f"| {name} | {len(n)} | " if k == 0 else "| | | ")
            normals = (f"{100 * flipped:.2f} % | {100 * inward:.2f} % | {repairs} | " if k == 0 else "| | | ")
            truth = f"{np.mean(H[m]):+.4f}" if np.ptp(H[m]) < 1e-9 else f"{H[m].min():+.3f} … {H[m].max():+.3f}"
            row = [cells[e][0][k] + (f" ({cells[e][1]} zero)" if k == 0 and cells[e][1] else "") for e in estimators]
            print(head + f"{sheet} | {truth} | " + normals + " | ".join(row) + " |")
        sys.stdout.flush()
        del caught, start


if __name__ == "__main__":
    main()
