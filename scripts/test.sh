#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite with ctest: the normal build
# (configured with every optional suite required: a missing tool is a configure error naming it),
# then the same suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/, only
# the targets its tests and the fuzzers run), then every fuzz target for a bounded time
# (FUZZ_SECONDS each, default 10). Prints each phase's time and the total, also when a phase
# fails (CI must stay under 15 minutes from a clean clone: docs/performance.md, "CI's time").
set -euo pipefail
cd "$(dirname "$0")/.."

start=$SECONDS
phases=()
report() {
  local status=$?
  echo
  echo "test.sh: time by phase"
  for p in "${phases[@]}"; do echo "  $p"; done
  echo "  total: $((SECONDS - start)) s$([ "$status" -eq 0 ] || echo " (stopped by a failure, exit $status)")"
}
trap report EXIT
# phase NAME COMMAND...: runs COMMAND and records how long it took.
phase() {
  local name=$1
  shift
  local t=$SECONDS
  echo "test.sh: $name ..."
  "$@"
  phases+=("$name: $((SECONDS - t)) s")
  echo "test.sh: $name: $((SECONDS - t)) s"
}

jobs=$(nproc)
phase "install (scripts/install-deps.sh)" scripts/install-deps.sh
phase "build (Release, build/)" scripts/build.sh --no-install -DRTHS_REQUIRE_ALL_TESTS=ON
phase "ctest (Release)" ctest --test-dir build --output-on-failure -j"$jobs"
phase "build (ASan and UBSan, build-asan/)" scripts/sanitize.sh --build-only
phase "ctest (ASan and UBSan)" scripts/sanitize.sh --test-only
phase "fuzz (${FUZZ_SECONDS:-10} s a target)" scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
