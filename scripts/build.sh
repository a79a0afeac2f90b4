#!/usr/bin/env bash
# Configures and builds dlap (Release) in build/ (or $DLAP_BUILD_DIR). Extra arguments go to CMake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DLAP_BUILD_DIR:-$root/build}"
jobs="${DLAP_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j "$jobs"
