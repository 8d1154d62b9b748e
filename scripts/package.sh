#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the dependencies, builds (Release) and makes the Debian package build/subsim_VERSION_ARCH.deb
# (`sudo apt install ./build/subsim_*.deb` installs it with its dependencies).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh package
scripts/build.sh package
(cd build && cpack -G DEB)
ls build/subsim_*.deb
