#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite with ctest: the normal build,
# then the same suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/), then
# every fuzz target for a bounded time (FUZZ_SECONDS each, default 10: CI has 20 minutes in all).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
scripts/sanitize.sh
scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
