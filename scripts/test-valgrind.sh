#!/usr/bin/env bash
# Runs the dlap tool under valgrind's memcheck on the paths that reach code ASan cannot see
# (uninstrumented libraries: libstdc++'s list hooks inside CGAL's algorithms, ImageIO's C
# readers, zlib): VCM and jet normals, the curvature estimators, ImageIO on broken files.
# CGAL 5.5's VCM corrupted the heap there while ASan reported nothing (doc/reliability.md).
#
#   scripts/test-valgrind.sh [DLAP]     DLAP: the tool to run (default build/dlap)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dlap="${1:-$root/build/dlap}"
command -v valgrind > /dev/null || { echo "test-valgrind.sh: valgrind is not installed" >&2; exit 2; }
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
printf '#I' > "$scratch/short.inr"
printf '\037\213\010\000garbage' > "$scratch/garbage.inr.gz"
head -c 348 /dev/zero | tr '\0' x > "$scratch/bad.hdr"

status=0
check() {  # check EXPECTED_EXIT ARGS...: no valgrind report, and the expected exit code
  local expected="$1"
  shift
  local code=0
  valgrind -q --error-exitcode=99 --exit-on-first-error=yes "$dlap" "$@" -q > /dev/null 2> "$scratch/log" || code=$?
  if [ "$code" -ne "$expected" ]; then
    echo "FAILED (exit $code, expected $expected): dlap $*" >&2
    tail -30 "$scratch/log" >&2
    status=1
  else
    echo "ok: dlap $*"
  fi
}
# Small inputs: under valgrind CGAL's geometry is far slower than natively (a torus at h = 0.2
# ran over 20 minutes against 0.2 s), so each case takes seconds.
check 0 normals --shape sphere --h 0.5 --estimator vcm
check 0 normals --shape sphere --h 0.2 --estimator vcm
check 0 normals --shape sphere --h 0.2 --estimator jet
check 0 curvature --shape sphere --h 0.2 --estimator cnc
check 0 curvature --shape sphere --h 0.2 --estimator lh
check 2 surface --input "$scratch/short.inr"
check 2 surface --input "$scratch/garbage.inr.gz"
check 2 surface --input "$scratch/bad.hdr"
exit $status
