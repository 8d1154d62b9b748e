#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Configures and builds subsim in Release into build/ (ccache is used when present), by the
# presets of CMakePresets.json.
#
#   scripts/build.sh [all|demo|package] [CMAKE_ARGS...]
#
#   all      (default) everything: the libraries, the executable, the Python module (when
#            pybind11 is found), the tests and the benchmarks
#   demo     the subsim executable alone: no tests, benchmarks or Python module
#   package  what the Debian package holds: the executable, the libraries and the Python module
set -euo pipefail
cd "$(dirname "$0")/.."
what=all
case ${1:-} in all|demo|package) what=$1; shift ;; esac
jobs=$(nproc 2>/dev/null || echo 2)
# The options of each build are its preset's (CMakePresets.json).
cmake --preset "$what" "$@" >/dev/null
cmake --build --preset "$what" -j"$jobs"
