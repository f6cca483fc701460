#!/usr/bin/env bash
# Installs the Debian 12 packages rths needs to build and test, only those that are missing.
# Usage: scripts/install-deps.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libtbb-dev libboost-random-dev libhdf5-dev hdf5-tools zlib1g-dev
  libtoml11-dev libcli11-dev libfmt-dev libmatio-dev librandom123-dev nlohmann-json3-dev libhwy-dev libnlopt-cxx-dev
  libopenmpi-dev openmpi-bin
  catch2
  python3-h5py python3-numpy python3-matplotlib python3-dev python3-pandas python3-pytest python3-scipy pybind11-dev
  python3-venv python3-pip python3-setuptools
  octave liboctave-dev octave-signal octave-control python3-openturns chromium
  clang libclang-rt-14-dev
  texlive-latex-base texlive-latex-recommended poppler-utils
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "rths: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "rths: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
