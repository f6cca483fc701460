#!/usr/bin/env bash
# Builds rths with clang, AddressSanitizer and UndefinedBehaviorSanitizer (and libFuzzer
# coverage, so that the fuzz targets come from the same build) in build-asan/, and runs the test
# suite there. Tests that build or start other programs against an installed rths (the example
# plug-ins), MPI and the Python analysis tests run in the normal build only (label no-sanitizer).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O1 \
  -DCMAKE_C_FLAGS_RELEASE=-O1 -DRTHS_SANITIZE=ON -DRTHS_BUILD_FUZZERS=ON -DRTHS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers.supp:print_suppressions=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE no-sanitizer
