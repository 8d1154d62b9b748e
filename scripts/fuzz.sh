#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs every libFuzzer target (tests/fuzz) for SECONDS each (default 60), seeded from the
# committed corpora (tests/fuzz/corpus/TARGET, made from the shipped datasets). New inputs go to
# build-san/fuzz/corpus/TARGET, crashes to build-san/fuzz/crashes/TARGET/. Prints executions per
# target; exits non-zero on the first target that crashes, hangs (> 10 s on one input) or runs
# out of memory (2 GB). Needs the build of scripts/sanitize.sh (it configures one if missing).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh sanitize
secs=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_vehicle fuzz_geometry fuzz_maneuver fuzz_fit_config fuzz_sensitivity_config fuzz_trial_csv fuzz_override fuzz_fit_report fuzz_gnuplot_quote fuzz_output_guard fuzz_cli)
fi
if [ ! -f build-san/CMakeCache.txt ]; then
  cmake --preset sanitize >/dev/null
fi
cmake --build build-san -j"$(nproc 2>/dev/null || echo 2)" --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${targets[@]}"; do
  work=build-san/fuzz/corpus/$t crashes=build-san/fuzz/crashes/$t
  mkdir -p "$work" "$crashes"
  log=build-san/fuzz/$t.log
  if build-san/tests/fuzz/"$t" "$work" tests/fuzz/corpus/"$t" -max_total_time="$secs" -timeout=10 \
       -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$crashes/" >"$log" 2>&1; then
    execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
    cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -o 'cov: [0-9]*' || true)
    echo "fuzz: $t: ${execs:-?} executions in $secs s, $cov, no crash"
  else
    echo "fuzz: $t FAILED (see $log; the input is in $crashes/):"
    grep -E 'ERROR|fuzz:|SUMMARY|runtime error|No such file' "$log" | head -5 || true
    status=1
  fi
done
exit $status
