#!/usr/bin/python3
"""Anisotropic voxels against cubes: the E3 runs of `dlap study curvature --voxel-shape A:B:C`
set side by side (issue #17, item 3).

usage: /usr/bin/python3 scripts/plot_anisotropic.py OUT_DIR SHAPE_DIR...

Each SHAPE_DIR holds an e3.csv and e3.json written by `dlap study curvature --voxel-shape ...`
(h there is the largest voxel size). Writes OUT_DIR/anisotropic.md (for each shape and
estimator: the mean error of Ĥ at every h and the fitted rate γ of the mean error, one column
per voxel shape) and OUT_DIR/anisotropic_<shape>.png (mean error against h, one colour per
estimator, one line style per voxel shape). Needs matplotlib (Debian: python3-matplotlib);
exits with code 3 when it is missing.
"""
import csv
import json
import math
import os
import sys


def fail(message, code=2):
    print("plot_anisotropic.py: error: " + message, file=sys.stderr)
    sys.exit(code)


def load(directory):
    try:
        with open(os.path.join(directory, "e3.json")) as f:
            voxel_shape = json.load(f).get("voxel_shape", "1:1:1")
        with open(os.path.join(directory, "e3.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError) as e:
        fail("cannot read the study in " + directory + ": " + str(e))
    if not rows:
        fail(directory + "/e3.csv has no rows")
    return voxel_shape, rows


def rate(points):
    """Least-squares slope of log(error) against log(h)."""
    if len(points) < 2:
        return float("nan")
    xs = [math.log(h) for h, _ in points]
    ys = [math.log(e) for _, e in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def main():
    if len(sys.argv) < 3:
        fail("usage: plot_anisotropic.py OUT_DIR SHAPE_DIR...")
    out = sys.argv[1]
    studies = [load(d) for d in sys.argv[2:]]
    # series[(shape, estimator)][voxel_shape] = [(h, mean error), ...]
    series, shapes, estimators = {}, [], []
    for voxel_shape, rows in studies:
        for r in rows:
            key = (r["shape"], r["estimator"])
            if r["shape"] not in shapes:
                shapes.append(r["shape"])
            if r["estimator"] not in estimators:
                estimators.append(r["estimator"])
            series.setdefault(key, {}).setdefault(voxel_shape, []).append((float(r["h"]), float(r["mean_error"])))
    voxel_shapes = [v for v, _ in studies]
    os.makedirs(out, exist_ok=True)

    lines = ["# Anisotropic voxels against cubes (written by scripts/plot_anisotropic.py)", "",
             "Mean error of Ĥ against H(ξ(ṡ)) at each h (the largest voxel size), and the fitted rate γ "
             "of the mean error (error ~ h^γ). Voxel shape a:b:c: voxels of h a/m × h b/m × h c/m, m = max.", ""]
    for shape in shapes:
        lines += ["## " + shape, "", "| estimator | h | " + " | ".join(voxel_shapes) + " |",
                  "|---|---|" + "---|" * len(voxel_shapes)]
        for estimator in estimators:
            by_shape = series.get((shape, estimator), {})
            steps = sorted({h for v in by_shape.values() for h, _ in v}, reverse=True)
            for h in steps:
                cells = []
                for v in voxel_shapes:
                    found = [e for hh, e in by_shape.get(v, []) if hh == h]
                    cells.append("%.3g" % found[0] if found else "")
                lines.append("| %s | %g | %s |" % (estimator, h, " | ".join(cells)))
            lines.append("| %s | **γ** | %s |" % (estimator, " | ".join("%.2f" % rate(by_shape.get(v, [])) for v in voxel_shapes)))
        lines.append("")
    with open(os.path.join(out, "anisotropic.md"), "w") as f:
        f.write("\n".join(lines))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib is missing (Debian: apt-get install python3-matplotlib)", 3)
    styles = ["-", "--", ":", "-."]
    for shape in shapes:
        fig, ax = plt.subplots(figsize=(7, 5))
        for i, estimator in enumerate(estimators):
            colour = "C%d" % i
            for j, v in enumerate(voxel_shapes):
                points = sorted(series.get((shape, estimator), {}).get(v, []))
                if not points:
                    continue
                ax.loglog([h for h, _ in points], [e for _, e in points], styles[j % len(styles)], color=colour,
                          marker="o", markersize=3, label="%s %s (γ %.2f)" % (estimator, v, rate(points)))
        ax.set_xlabel("h (largest voxel size)")
        ax.set_ylabel("mean |Ĥ − H|")
        ax.set_title(shape + ": cubes against anisotropic voxels")
        ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "anisotropic_%s.png" % shape), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
