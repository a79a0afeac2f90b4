#!/usr/bin/env bash
# Builds the libFuzzer programs of fuzz/ with clang (ASan + UBSan) in a separate build folder
# and runs each for a bounded time on its corpus (fuzz/corpus/<target>).
#
#   scripts/fuzz.sh [-t SECONDS] [TARGET...]      configure + build build-fuzz/, then run
#   scripts/fuzz.sh --run-only BUILD_DIR [TARGET...]   run already built fuzzers (the `fuzz` target)
#
# TARGET: vol longvol raw off ply obj formula nii niigz nrrd mha tif inr inrgz hdr hdf5 (default: all). Environment:
#   DLAP_FUZZ_SECONDS    seconds per fuzzer (default 60; -t overrides)
#   DLAP_FUZZ_BUILD_DIR  build folder (default build-fuzz)
#   DLAP_JOBS            build jobs (default: nproc)
#   DLAP_FUZZ_ARGS       extra libFuzzer flags (e.g. "-jobs=2 -workers=2")
#   CXX_FUZZ             the clang++ to use (default: clang++ on the PATH)
# New corpus entries go to BUILD_DIR/corpus/<target> (the source corpus is never written),
# crashing inputs to BUILD_DIR/artifacts/<target>/. Exits 1 when a fuzzer found a crash:
# copy the input to test/fuzz_regressions/<target>/, fix the reader, and run
# test_fuzz_regressions.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${DLAP_FUZZ_SECONDS:-60}"
build="${DLAP_FUZZ_BUILD_DIR:-$root/build-fuzz}"
run_only=0
all_targets=(vol longvol raw off ply obj formula nii niigz nrrd mha tif inr inrgz hdr hdf5)

while [ $# -gt 0 ]; do
  case "$1" in
    -t) seconds="$2"; shift 2 ;;
    --run-only) run_only=1; build="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

if [ "$run_only" -eq 0 ]; then
  cxx="${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14 || true)}"
  if [ -z "$cxx" ]; then
    echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2
    exit 2
  fi
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
        -DDLAP_BUILD_FUZZERS=ON -DDLAP_BUILD_TESTS=OFF -DDLAP_BUILD_APPS=OFF \
        -DDLAP_BUILD_EXAMPLES=OFF -DDLAP_BUILD_BENCHMARKS=OFF > /dev/null
  programs=()
  for t in "${targets[@]}"; do programs+=("fuzz_$t"); done
  cmake --build "$build" -j "${DLAP_JOBS:-$(nproc)}" --target "${programs[@]}"
fi

max_len() {
  case "$1" in
    vol|longvol|nii|nrrd|mha|tif) echo 16384 ;;
    raw) echo 4096 ;;
    off|ply|obj) echo 8192 ;;
    formula) echo 256 ;;
  esac
}

# The harness writes each input to a scratch file; libFuzzer ends without running destructors,
# so keep the scratch folders in the build folder.
export DLAP_FUZZ_SCRATCH="$build/scratch"
# Leaks inside third-party libraries on malformed files (libhdf5's error paths) are not dlap's.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/scripts/lsan-third-party.supp:print_suppressions=0}"
# A library asking for an absurd allocation (libhdf5 on a crafted size) gets NULL, as it would
# without the sanitizer, and reports its error; a dlap allocation that fails still escapes as
# std::bad_alloc, which the harness does not swallow.
export ASAN_OPTIONS="${ASAN_OPTIONS:-allocator_may_return_null=1}"
mkdir -p "$DLAP_FUZZ_SCRATCH"
failed=()
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz.sh: $bin is not built" >&2; exit 2; }
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  dict=()
  [ -f "$root/fuzz/dict/$t.dict" ] && dict=(-dict="$root/fuzz/dict/$t.dict")
  echo "== fuzz_$t: $seconds s"
  # shellcheck disable=SC2086
  if ! "$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len="$(max_len "$t")" \
       -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" ${DLAP_FUZZ_ARGS:-} \
       "$work" "$root/fuzz/corpus/$t" 2> "$build/fuzz_$t.log"; then
    failed+=("$t")
    tail -n 40 "$build/fuzz_$t.log" >&2
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/fuzz_$t.log" || true
  fi
done

rm -rf "$DLAP_FUZZ_SCRATCH"

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: crashes in: ${failed[*]} (inputs under $build/artifacts/)" >&2
  exit 1
fi
echo "fuzz.sh: no crash in ${targets[*]}"
