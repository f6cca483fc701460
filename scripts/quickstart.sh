#!/usr/bin/env bash
# The main job: install what is missing, build, run the quickstart study (PI-P and SMC, cases 1-4,
# El Centro, nominal + 63 perturbed plants) and print its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/rths run studies/quickstart.toml
build/rths summary results/quickstart.h5
