#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer (-DDLAP_SANITIZE=ON)
# in a separate build folder and runs it with CTest. Takes about 17 minutes on 2 cores for the
# whole suite: CI runs it as its own job (.github/workflows/sanitizers.yml), not in .ci/run.
#
#   scripts/test-sanitizers.sh                 every test
#   scripts/test-sanitizers.sh PROGRAM...      only these test programs (test/CMakeLists.txt: e.g.
#                                              test_volumes, the readers and shapes); GoogleTest's
#                                              GTEST_FILTER narrows further (GTEST_FILTER='Volume_io.*')
# Environment: DLAP_ASAN_BUILD_DIR (default build-asan), DLAP_JOBS (default nproc),
# DLAP_SANITIZE_OPT (default -O1: sanitizer builds at -O2 take much longer to compile).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DLAP_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${DLAP_JOBS:-$(nproc)}"
opt="${DLAP_SANITIZE_OPT:--O1}"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt -g -DNDEBUG" \
      -DDLAP_SANITIZE=ON -DDLAP_BUILD_TESTS=ON -DDLAP_BUILD_APPS=ON \
      -DDLAP_BUILD_EXAMPLES=OFF -DDLAP_BUILD_BENCHMARKS=OFF > /dev/null

# Every report is an error: no leak of ours is tolerated, UBSan stops at the first finding.
# Open MPI's own allocations kept until exit are suppressed (scripts/lsan-third-party.supp; its
# components stay loaded so that their frames have names, and the MPI tests unwind fully).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/scripts/lsan-third-party.supp:print_suppressions=0}"
export OMPI_MCA_mca_base_component_disable_dlclose=1

if [ $# -gt 0 ]; then
  # A subset: build those test programs and run them directly (CTest knows the tests by their
  # GoogleTest names, not by program); GoogleTest itself reads GTEST_FILTER.
  cmake --build "$build" -j "$jobs" --target "$@"
  status=0
  for t in "$@"; do
    echo "== $t (ASan + UBSan)"
    (cd "$build/test" && "./$t") || status=1
  done
  exit $status
fi
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs"
