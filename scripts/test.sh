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

# The Python package as installed: importable from the prefix's site-packages folder.
if compgen -G "$build/python/dlap/_dlap*.so" > /dev/null; then
  module="$(find "$prefix" -name '_dlap*.so' | head -n 1)"
  [ -n "$module" ] || { echo "the Python module was built but not installed under $prefix" >&2; exit 1; }
  echo "== import dlap from the installed package ($(dirname "$(dirname "$module")"))"
  PYTHONPATH="$(dirname "$(dirname "$module")")" /usr/bin/python3 -c "
import dlap, os
assert os.path.dirname(dlap.__file__).startswith('$prefix'), dlap.__file__
s = dlap.DigitalSurface.from_shape('sphere', h=0.1)
assert s.number_of_surfels == 1902, s.number_of_surfels
print('dlap', dlap.__version__, 'from', dlap.__file__, ':', s)"
fi
