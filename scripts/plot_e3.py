#!/usr/bin/python3
"""Log-log plots of experiment E3 (METHOD §8): mean-curvature estimators against h.

usage: /usr/bin/python3 scripts/plot_e3.py DIR
       /usr/bin/python3 scripts/plot_e3.py --picture GOURSAT_LH.ply OUT.png

Reads DIR/e3.csv and DIR/gamma.csv (written by `dlap study curvature`) and writes
DIR/e3_<shape>.png (l∞ and mean error of Ĥ against h, one curve per estimator, fitted γ in
the legend); when DIR/goursat_lh.ply exists, also renders Ĥ_{L_h} on the Goursat surface to
DIR/goursat_lh.png with POV-Ray through scripts/render_povray.py (with a warning and no
picture when POV-Ray is not installed: apt-get install povray). --picture renders only that
picture (scripts/make_pictures.sh uses it). Needs matplotlib (Debian: apt-get install
python3-matplotlib); exits with code 3 and a clear message when it is missing.
"""
import csv
import os
import re
import shutil
import subprocess
import sys


def fail(message, code=2):
    print("plot_e3.py: error: " + message, file=sys.stderr)
    sys.exit(code)


def read(path, needed):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail("cannot read " + path + ": " + str(e))
    if not rows or not needed.issubset(rows[0].keys()):
        fail(path + " has no rows with the columns " + ", ".join(sorted(needed)))
    return rows


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--picture":
        if not os.path.exists(sys.argv[2]):
            fail("cannot read " + sys.argv[2] + ": no such file")
        render_goursat(sys.argv[2], sys.argv[3])
        return
    if len(sys.argv) != 2:
        fail("usage: /usr/bin/python3 scripts/plot_e3.py DIR (DIR holds e3.csv and gamma.csv), "
             "or --picture GOURSAT_LH.ply OUT.png")
    directory = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is not available to " + sys.executable + " (" + str(e) +
             "); install it with: apt-get install python3-matplotlib", 3)
    rows = read(os.path.join(directory, "e3.csv"), {"shape", "h", "estimator", "linf", "mean_error"})
    gammas = read(os.path.join(directory, "gamma.csv"), {"shape", "estimator", "gamma_linf", "gamma_mean"})
    rate = {(g["shape"], g["estimator"]): (float(g["gamma_linf"]), float(g["gamma_mean"])) for g in gammas}
    shapes, estimators = [], []
    for r in rows:
        if r["shape"] not in shapes:
            shapes.append(r["shape"])
        if r["estimator"] not in estimators:
            estimators.append(r["estimator"])
    for shape in shapes:
        figure, axes = plt.subplots(1, 2, figsize=(11, 4.6))
        for e in estimators:
            points = sorted((float(r["h"]), float(r["linf"]), float(r["mean_error"]))
                            for r in rows if r["shape"] == shape and r["estimator"] == e)
            if not points:
                continue
            g = rate.get((shape, e), (float("nan"), float("nan")))
            style = dict(marker="o", markersize=3, linewidth=2.2 if e == "lh" else 1.2)
            hs = [p[0] for p in points]
            axes[0].loglog(hs, [p[1] for p in points], label="%s (γ = %.2f)" % (e, g[0]), **style)
            axes[1].loglog(hs, [p[2] for p in points], label="%s (γ = %.2f)" % (e, g[1]), **style)
        for ax, title in zip(axes, ("l∞ error", "mean error")):
            ax.set_xlabel("h")
            ax.set_ylabel(title + " of Ĥ")
            ax.set_title("%s, %s" % (shape, title))
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        figure.suptitle("E3: mean curvature, II normals")
        figure.tight_layout()
        out = os.path.join(directory, "e3_%s.png" % shape)
        figure.savefig(out, dpi=90)
        plt.close(figure)
        print("wrote " + out)
    ply = os.path.join(directory, "goursat_lh.ply")
    if os.path.exists(ply):
        render_goursat(ply, os.path.join(directory, "goursat_lh.png"))


def render_goursat(ply, png):
    """Ĥ_{L_h} on the Goursat surface (the E3 picture), rendered by POV-Ray."""
    if shutil.which("povray") is None:
        print("plot_e3.py: warning: POV-Ray (povray) is not installed: %s not rendered; "
              "install it with: apt-get install povray" % png, file=sys.stderr)
        return
    renderer = os.path.join(os.path.dirname(os.path.abspath(__file__)), "render_povray.py")
    # The study writes "..., h = 0.2" in a comment of the PLY header.
    with open(ply, "rb") as f:
        match = re.search(rb"^comment .*h = ([0-9.eE+-]+)", f.read(4096), re.MULTILINE)
    title = "Goursat surface" + (", h = " + match.group(1).decode() if match else "") + \
        r": $\hat{H}$ from $L_h$ (E3)"
    # Fixed range about 0: the true H on this surface spans about [-0.107, 0.345].
    result = subprocess.run([sys.executable, renderer, ply, png, "--property", "mean_curvature",
                             "--range", "-0.35", "0.35", "--label", r"mean curvature $\hat{H}$ ($L_h$)",
                             "--title", title])
    if result.returncode != 0:
        fail("render_povray.py failed on " + ply, result.returncode)


if __name__ == "__main__":
    main()
