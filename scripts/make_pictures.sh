#!/usr/bin/env bash
# Regenerates every picture of doc/pictures/ (and doc/results/e3/goursat_lh.png) from dlap and
# the data of data/, rendered by POV-Ray through scripts/render_povray.py; see doc/pictures.md.
#
# usage: scripts/make_pictures.sh [DLAP]     (DLAP: the dlap binary, default build/dlap)
#
# Needs POV-Ray (apt-get install povray) and matplotlib (apt-get install python3-matplotlib);
# PYTHON overrides the interpreter (default /usr/bin/python3, which has Debian's matplotlib),
# THREADS the POV-Ray threads (default 2). About 2 minutes on 2 cores, half of it the
# eigenfunctions of L_h on the Goursat surface.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dlap=${1:-$root/build/dlap}
python=${PYTHON:-/usr/bin/python3}
threads=${THREADS:-2}
pictures=$root/doc/pictures
bunny=$root/data/bunny-64.vol

fail() { echo "make_pictures.sh: error: $*" >&2; exit 2; }
[ -x "$dlap" ] || fail "$dlap is not an executable dlap (build it: scripts/build.sh, or pass its path)"
command -v povray >/dev/null || fail "POV-Ray is not installed (apt-get install povray)"
"$python" -c "import matplotlib, numpy" 2>/dev/null ||
  fail "$python has no matplotlib (apt-get install python3-matplotlib, or set PYTHON)"
[ -r "$bunny" ] || fail "cannot read $bunny"
mkdir -p "$pictures"

work=$(mktemp -d "${TMPDIR:-/tmp}/make_pictures.XXXXXX")
trap 'rm -rf "$work"' EXIT
start=$SECONDS

step() { echo "[make_pictures $((SECONDS - start)) s] $*"; }
run() { echo "  \$ $*"; "$@"; }
render() { run "$python" "$root/scripts/render_povray.py" "$@" --threads "$threads"; }
# dlap_json OUT.json dlap ARGS...: runs dlap with --json into OUT.json and prints a summary.
dlap_json() {
  local out=$1
  shift
  echo "  \$ $* --json > $out"
  "$@" --json > "$out"
  "$python" - "$out" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
keys = [k for k in ("surfels", "min", "max", "linf", "mean_error", "t", "seconds") if k in r]
line = ", ".join(("%s %d" if isinstance(r[k], int) else "%s %.4g") % (k, r[k]) for k in keys)
if "eigenvalues" in r:
    line += ", eigenvalues " + " ".join("%.4g" % v for v in r["eigenvalues"])
print("    " + line)
PY
}

# Views: the Goursat surface from its default (35°, 25°); the bunny stands on its base along +x.
bunny_view=(--up=x --azimuth 330 --elevation 20)

step "1/7 Ĥ_{L_h} on the Goursat surface, h = 0.1 (t = 1.5 h^(1/3), II normals R = 3 h^(1/3), as in E3)"
dlap_json "$work/goursat_curvature.json" \
  "$dlap" curvature --shape goursat --h 0.1 --estimator lh --c 1.5 --radius-k 3 --length-scale article -q -o "$work/goursat_curvature.ply"
render "$work/goursat_curvature.ply" "$pictures/goursat_curvature.png" --property mean_curvature \
  --range -0.35 0.35 --label 'mean curvature $\hat{H}$ ($L_h$)' \
  --title 'Goursat surface, h = 0.1: $\hat{H}$ from $L_h$ (236,094 surfels)'

step "2/7 Ĥ_{L_h} on the Goursat surface, h = 0.2: doc/results/e3/goursat_lh.png (the PLY of dlap study curvature)"
run "$dlap" study curvature --shapes goursat --estimators lh --goursat-h 0.2 --picture-h 0.2 \
  --out "$work/e3" --no-plot --json -q > /dev/null
run "$python" "$root/scripts/plot_e3.py" --picture "$work/e3/goursat_lh.ply" "$root/doc/results/e3/goursat_lh.png"

step "3/7 Ĥ_{L_h} on bunny-64.vol (t = 4 voxel², II normals R = 3 voxels)"
dlap_json "$work/bunny_lh.json" \
  "$dlap" curvature --input "$bunny" --estimator lh --t 4 --radius-k 3 --length-scale article -q -o "$work/bunny_lh.ply"
render "$work/bunny_lh.ply" "$pictures/bunny64_curvature.png" --property mean_curvature \
  "${bunny_view[@]}" --label 'mean curvature $\hat{H}$ ($L_h$), 1/voxel' \
  --title 'bunny-64.vol: $\hat{H}$ from $L_h$ (t = 4 voxel²)'

step "4/7 Ĥ by the corrected normal current on bunny-64.vol (R = 3 voxels, as examples/vol_curvature.cpp)"
dlap_json "$work/bunny_cnc.json" \
  "$dlap" curvature --input "$bunny" --estimator cnc --radius 3 --radius-k 3 --length-scale article -q -o "$work/bunny_cnc.ply"
render "$work/bunny_cnc.ply" "$pictures/bunny64_cnc.png" --property mean_curvature \
  "${bunny_view[@]}" --label 'mean curvature $\hat{H}$ (CNC), 1/voxel' \
  --title 'bunny-64.vol: $\hat{H}$ (CNC, R = 3 voxels)'

step "5/7 eigenfunctions of L_h on the Goursat surface, h = 0.25 (about 1 min)"
dlap_json "$work/goursat_spectrum.json" \
  "$dlap" spectrum --shape goursat --h 0.25 --count 8 --c 0.1 --length-scale article -q -o "$work/goursat_spectrum.ply"
render "$work/goursat_spectrum.ply" "$pictures/goursat_eigenfunctions.png" \
  --property phi1 phi2 phi3 phi4 phi5 phi6 --grid 2 3 --width 760 \
  --spectrum-json "$work/goursat_spectrum.json" --label 'eigenfunction $\varphi_k$ of $L_h$' \
  --title 'Goursat surface, h = 0.25: first eigenfunctions of $L_h$'

step "6/7 eigenfunctions of L_h on bunny-64.vol (t = 4 voxel², II normals R = 4 voxels)"
# R = 4: with R = 2 or 3 voxels one surfel gets μ = 0 and the mass matrix is singular (doc/pictures.md).
dlap_json "$work/bunny_spectrum.json" \
  "$dlap" spectrum --input "$bunny" --t 4 --radius-k 4 --length-scale article --count 8 -q -o "$work/bunny_spectrum.ply"
render "$work/bunny_spectrum.ply" "$pictures/bunny64_eigenfunctions.png" \
  --property phi1 phi2 phi3 phi4 --grid 2 2 "${bunny_view[@]}" \
  --spectrum-json "$work/bunny_spectrum.json" --label 'eigenfunction $\varphi_k$ of $L_h$' \
  --title 'bunny-64.vol: first eigenfunctions of $L_h$'

step "7/7 one scan at three radii: CNC on bunny-64.vol with R = 3, 6 and 12 voxels (default normals; the default R is 6.4)"
for r in 3 6 12; do
  dlap_json "$work/bunny_cnc_r$r.json" \
    "$dlap" curvature --input "$bunny" --estimator cnc --radius "${r}vox" -q -o "$work/bunny_cnc_r$r.ply"
  render "$work/bunny_cnc_r$r.ply" "$pictures/bunny64_cnc_r$r.png" --property mean_curvature \
    "${bunny_view[@]}" --range -0.1 0.25 --width 320 --label 'mean curvature $\hat{H}$ (CNC), 1/voxel' \
    --title "bunny-64.vol: CNC, R = $r voxels"
done

step "done"
ls -l "$pictures"/*.png "$root/doc/results/e3/goursat_lh.png"
