#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Configures and builds subsim in Release into build/ (ccache is used when present).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$jobs"
