#!/usr/bin/python3
"""Log-log plots of experiment E1 (METHOD §8): error of L_h u against h on the unit sphere.

usage: /usr/bin/python3 scripts/plot_e1.py DIR

Reads DIR/e1.csv (written by `dlap study consistency`) and writes one figure per
(normals, c), DIR/e1_<normals>_c<c>.png: one column per function u, the l∞ error on top
and the mean error below, one curve per alpha, with the fitted rate gamma in the legend.
Needs matplotlib (Debian: apt-get install python3-matplotlib); exits with code 3 and a
clear message when it is missing.
"""
import csv
import math
import os
import sys
from fractions import Fraction


def fail(message, code=2):
    print("plot_e1.py: error: " + message, file=sys.stderr)
    sys.exit(code)


def main():
    if len(sys.argv) != 2:
        fail("usage: /usr/bin/python3 scripts/plot_e1.py DIR (DIR holds e1.csv)")
    directory = sys.argv[1]
    path = os.path.join(directory, "e1.csv")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is not available to " + sys.executable + " (" + str(e) +
             "); install it with: apt-get install python3-matplotlib", 3)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail("cannot read " + path + ": " + str(e))
    needed = {"normals", "h", "alpha", "c", "u", "linf", "mean_error"}
    if not rows or not needed.issubset(rows[0].keys()):
        fail(path + " has no E1 rows (columns " + ", ".join(sorted(needed)) + ")")

    def label(alpha):
        return str(Fraction(alpha).limit_denominator(24))

    def slope(hs, errors):
        points = [(math.log(h), math.log(e)) for h, e in zip(hs, errors) if e > 0]
        if len(points) < 2:
            return float("nan")
        mx = sum(p[0] for p in points) / len(points)
        my = sum(p[1] for p in points) / len(points)
        sxx = sum((p[0] - mx) ** 2 for p in points)
        return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx if sxx > 0 else float("nan")

    functions = []
    for r in rows:
        if r["u"] not in functions:
            functions.append(r["u"])
    titles = {"z": "u = z", "x2": "u = x²", "ex": "u = eˣ"}
    groups = sorted({(r["normals"], float(r["c"])) for r in rows})
    for normals, c in groups:
        selected = [r for r in rows if r["normals"] == normals and float(r["c"]) == c]
        alphas = sorted({float(r["alpha"]) for r in selected}, reverse=True)
        fig, axes = plt.subplots(2, len(functions), figsize=(4.2 * len(functions), 7.5), squeeze=False)
        for j, u in enumerate(functions):
            for i, (column, name) in enumerate((("linf", "l∞ error"), ("mean_error", "mean error"))):
                ax = axes[i][j]
                for alpha in alphas:
                    curve = sorted((float(r["h"]), float(r[column])) for r in selected
                                   if r["u"] == u and float(r["alpha"]) == alpha)
                    if not curve:
                        continue
                    hs, errors = zip(*curve)
                    ax.loglog(hs, errors, "o-", markersize=4,
                              label="α = %s (γ = %.2f)" % (label(alpha), slope(hs, errors)))
                ax.set_xlabel("h")
                ax.set_ylabel(name)
                ax.set_title("%s, %s" % (titles.get(u, "u = " + u), name))
                ax.grid(True, which="both", alpha=0.3)
                ax.legend(fontsize=7)
        fig.suptitle("E1: L_h on the unit sphere, %s normals, t = %g h^α" % (normals, c))
        fig.tight_layout()
        out = os.path.join(directory, "e1_%s_c%g.png" % (normals, c))
        fig.savefig(out, dpi=110)
        plt.close(fig)
        print("plot_e1.py: wrote " + out)


if __name__ == "__main__":
    main()
