#!/usr/bin/env bash
# The main job: install what is missing, build, and reproduce the papers' J tables
# (PI-P and SMC, cases 1-4, El Centro, nominal plant).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/rths reproduce
