#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite with ctest: the normal build
# (configured with every optional suite required: a missing tool is a configure error naming it),
# then the same suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/), then
# every fuzz target for a bounded time (FUZZ_SECONDS each, default 10: CI has 20 minutes in all).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh -DRTHS_REQUIRE_ALL_TESTS=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"
scripts/sanitize.sh
scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
