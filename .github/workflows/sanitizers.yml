# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (separate build folder,
# -O1), as its own job: it takes about 17 minutes on 2 cores, so the main suite (.ci/run)
# does not include it; the tool under valgrind; a short fuzzing run. See doc/reliability.md.
name: sanitizers
on:
  push:
  pull_request:
  workflow_dispatch:
jobs:
  asan-ubsan:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 90
    steps:
      - name: Tools needed by checkout
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Dependencies
        run: bash scripts/install-deps.sh
      - name: Build and test with ASan + UBSan
        run: bash scripts/test-sanitizers.sh
  valgrind:
    # The tool under valgrind on the paths ASan cannot see into (CGAL's VCM and jet fitting,
    # ImageIO on broken files): scripts/test-valgrind.sh.
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 60
    steps:
      - name: Tools needed by checkout
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Dependencies
        run: bash scripts/install-deps.sh && apt-get install -y -qq --no-install-recommends valgrind
      - name: Build the tool
        run: cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDLAP_BUILD_TESTS=OFF -DDLAP_BUILD_PYTHON=OFF && cmake --build build -j 2 --target dlap_cli
      - name: Run it under valgrind
        run: bash scripts/test-valgrind.sh build/dlap
  fuzz:
    # A short fuzzing run of every reader (libFuzzer, clang from Debian), 60 s each.
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 45
    steps:
      - name: Tools needed by checkout
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Dependencies
        run: bash scripts/install-deps.sh && apt-get install -y -qq --no-install-recommends clang
      - name: Fuzz each reader for 60 s
        run: DLAP_FUZZ_SECONDS=60 bash scripts/fuzz.sh
      - name: Keep the crashing inputs
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: fuzz-artifacts
          path: build-fuzz/artifacts/
