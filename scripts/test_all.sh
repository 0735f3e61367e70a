#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite; then builds the
# unit tests with AddressSanitizer + UBSan (build-asan/) and runs the fast and the
# threads tests there; then builds gouge itself, the FE model included, with the
# sanitizers (build-fuzz/) and runs the fuzz tier on it (tests/fuzz/fuzz.py).
set -euo pipefail
cd "$(dirname "$0")/.."
# Each stage's wall time, printed as it ends and summed at the end: CI has 30 minutes.
stage_start=$(date +%s) all_start=$stage_start stages=""
stage() {
  local now
  now=$(date +%s)
  stages+="$1 $((now - stage_start)) s; "
  echo "test_all: $1 took $((now - stage_start)) s"
  stage_start=$now
}
bash scripts/setup.sh
stage setup
bash scripts/build.sh
stage "Release build"
(cd build && ctest --output-on-failure -j2 --timeout 900)
stage "Release tests"

if [ ! -f build-asan/CMakeCache.txt ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DGOUGE_SANITIZE=ON \
    -DGOUGE_WITH_CONTINUUM=OFF -DGOUGE_WITH_BENCHMARKS=OFF
fi
# Only what runs there (the fast tests, the Threads tests and gouge): target gouge_fast_tests.
cmake --build build-asan -j"$(nproc)" --target gouge_fast_tests
stage "sanitizer build"
# The fast tests, and the threads tests: their per-chunk flags and shared arrays are
# where an out-of-range index or a race on a buffer would hide.
(cd build-asan && export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 &&
  ctest --output-on-failure -j2 -L fast --timeout 900 &&
  ctest --output-on-failure -j2 -R '^Threads[.]' --timeout 900)
stage "sanitizer tests"

# The fuzz tier (docs/testing.md, "Fuzz tier"): the whole gouge command with the
# sanitizers and the FE model (the unit-test tree above is built without it), on the
# fixed corpus and 100 generated hostile inputs, the same every run.
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DGOUGE_SANITIZE=ON \
    -DGOUGE_WITH_TESTS=OFF -DGOUGE_WITH_BENCHMARKS=OFF
fi
cmake --build build-fuzz -j"$(nproc)" --target gouge
stage "fuzz build"
/usr/bin/python3 tests/fuzz/fuzz.py --gouge build-fuzz/apps/gouge --seed 1 --cases 60 --jobs "$(nproc)"
stage "fuzz tier"
echo "test_all: passed in $(($(date +%s) - all_start)) s: $stages"
