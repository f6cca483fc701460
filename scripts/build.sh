#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds rths in build/ (Release).
# Usage: scripts/build.sh [--target T] [extra cmake arguments]
#   --target T   build only T and what it needs (scripts/quickstart.sh: rths_user, the command,
#                its libraries and the Python module); default: everything, tests included
set -euo pipefail
cd "$(dirname "$0")/.."
target=()
if [ "${1:-}" = "--target" ]; then
  target=(--target "$2")
  shift 2
fi
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)" "${target[@]}"
