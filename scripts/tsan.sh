#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# ThreadSanitizer (clang) over the tests that run threads, in build-tsan/: the sweep engine's
# parallel_for (sensitivity studies and their thread-count invariance, Sobol and Morris, failed
# runs in a pool), predict's draws on two threads, and CVODES solves run side by side. Any data
# race fails the test that triggered it. No suppressions.
#
#   scripts/tsan.sh [CTEST_ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh sanitize
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$jobs"
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
cd build-tsan
ctest -j"$jobs" --output-on-failure -R '^(Sensitivity|Parallel|Sampling|Morris|Sobol)\.|^Threads\.|^Predict\.ResultDoesNotDependOnTheThreadCount' "$@"
