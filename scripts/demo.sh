#!/usr/bin/env bash
# The main demo: installs what is missing, builds, and runs dlap on built-in inputs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" -DDLAP_BUILD_TESTS=OFF -DDLAP_BUILD_BENCHMARKS=OFF
dlap="${DLAP_BUILD_DIR:-$root/build}/dlap"
out="${DLAP_DEMO_DIR:-$root/build/demo}"
mkdir -p "$out"

echo
echo "== The digital surface of the unit sphere at h = 0.05 (--shape sphere)"
"$dlap" surface --shape sphere --h 0.05 -o "$out/sphere.ply" --dual "$out/sphere_dual.off" --quiet
echo
echo "== A torus, written as PLY with face properties"
"$dlap" surface --shape torus --h 0.05 -o "$out/torus.ply" --quiet
echo
echo "== A real voxel image (DGtal .vol): the Stanford bunny at 64^3"
"$dlap" surface --input "$root/data/bunny-64.vol" -o "$out/bunny-64.ply" --quiet
echo
echo "== Integral Invariant normals of the unit sphere at h = 0.02, against the true normals"
"$dlap" normals --shape sphere --h 0.02 -o "$out/sphere_normals.ply" --quiet
echo
echo "== The heat-kernel Laplace-Beltrami operator L_h applied to x^2 on the unit sphere"
"$dlap" laplace --shape sphere --h 0.02 --function x2 -o "$out/sphere_laplace_x2.ply" --quiet
echo
echo "Meshes written to $out (open the .ply files in MeshLab or ParaView)."
