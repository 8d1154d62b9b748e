#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian packages subsim builds and runs with; installs only what is missing.
# Usage: scripts/install_deps.sh            (needs root or sudo; apt-get)
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config
  libeigen3-dev            # Eigen 3.4
  libceres-dev             # Ceres 2.1 (Jets now; least squares for fitting)
  libsundials-dev          # SUNDIALS 6.4 CVODES (second integrator, sensitivities)
  libboost-program-options-dev libboost-dev
  libyaml-cpp-dev          # vehicle and maneuver files
  nlohmann-json3-dev       # JSON reports
  libgtest-dev googletest  # tests
  libbenchmark-dev         # benchmarks
  gnuplot-nox              # plots
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module, against Debian's /usr/bin/python3
  python3-matplotlib       # the Python example's figure (docs/examples/notebook.py)
  clang libclang-rt-14-dev # sanitizer build and libFuzzer targets (scripts/sanitize.sh, fuzz.sh)
  libopenmpi-dev openmpi-bin  # runs over MPI ranks (docs/scaling.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
