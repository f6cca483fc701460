#!/usr/bin/env bash
# The main job: install what is missing, build what it runs (the rths command, its libraries and,
# when pybind11 is there, the Python module: target rths_user), run the quickstart study (PI-P and
# SMC, cases 1-4, El Centro, nominal + 63 perturbed plants) and print its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --target rths_user
build/rths run studies/quickstart.toml
build/rths summary results/quickstart.h5
