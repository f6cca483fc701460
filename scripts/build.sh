#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds rths in build/ (Release).
# Usage: scripts/build.sh [--no-install] [--target T] [extra cmake arguments]
#   --no-install  skip scripts/install-deps.sh (scripts/test.sh has run it)
#   --target T    build only T and what it needs (scripts/quickstart.sh: rths_user, the command,
#                 its libraries and the Python module); default: everything, tests included
# A new build folder uses Ninja (Debian ninja-build): it schedules both cores better than make
# and keeps every step's time in build/.ninja_log. An existing folder keeps its generator.
set -euo pipefail
cd "$(dirname "$0")/.."
install=1
if [ "${1:-}" = "--no-install" ]; then
  install=0
  shift
fi
target=()
if [ "${1:-}" = "--target" ]; then
  target=(--target "$2")
  shift 2
fi
[ "$install" -eq 0 ] || scripts/install-deps.sh
generator=()
if [ ! -f build/CMakeCache.txt ] && command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)" "${target[@]}"
