#!/usr/bin/env bash
# Builds rths with clang, AddressSanitizer and UndefinedBehaviorSanitizer (and libFuzzer
# coverage, so that the fuzz targets come from the same build) in build-asan/, and runs the test
# suite there. Tests that build or start other programs against an installed rths (the example
# plug-ins), MPI and the Python analysis tests run in the normal build only (label no-sanitizer),
# so the build makes only what the remaining tests and the fuzzers run (target
# rths_sanitizer_suite: no benchmarks, Python, MEX or tools of the normal build's suites).
# UBSan checks rths's own code and ASan all code (tests/ubsan-ignorelist.txt); the engine's setup
# sources, the command and the tests compile at -O0, the run sources at -O1 (CMakeLists.txt).
# Usage: scripts/sanitize.sh [--build-only | --test-only]
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}
case "$mode" in
  all | --build-only | --test-only) ;;
  *) echo "usage: scripts/sanitize.sh [--build-only | --test-only]" >&2; exit 2 ;;
esac
if [ "$mode" != --test-only ]; then
  scripts/install-deps.sh
  generator=()
  if [ ! -f build-asan/CMakeCache.txt ] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
  CC=clang CXX=clang++ cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
    -DCMAKE_C_FLAGS_RELEASE=-O1 -DRTHS_SANITIZE=ON -DRTHS_BUILD_FUZZERS=ON -DRTHS_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j"$(nproc)" --target rths_sanitizer_suite
fi
if [ "$mode" != --build-only ]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers.supp:print_suppressions=0
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE no-sanitizer
fi
