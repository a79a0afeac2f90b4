#!/usr/bin/env bash
# Installs what is missing, builds everything and runs the whole test suite (CTest +
# GoogleTest), then checks that an outside project can use the installed package.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DLAP_BUILD_DIR:-$root/build}"
bash "$root/scripts/install-deps.sh"
# Tests and benchmarks on explicitly: the demo configures the same build directory without them.
bash "$root/scripts/build.sh" -DDLAP_BUILD_TESTS=ON -DDLAP_BUILD_BENCHMARKS=ON
ctest --test-dir "$build" --output-on-failure --no-tests=error -j "$(nproc)"

echo "== find_package(dlap) from an out-of-tree consumer"
prefix="$build/install-test"
rm -rf "$prefix" "$build/consumer"
cmake --install "$build" --prefix "$prefix" > /dev/null
cmake -S "$root/test/consumer" -B "$build/consumer" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build/consumer" -j "$(nproc)" > /dev/null
"$build/consumer/dlap_consumer"
