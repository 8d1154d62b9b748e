#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Draws every trajectory CSV in a folder with `subsim plot` (track at equal scale, depth, roll and
# pitch, heading, velocities, control surfaces; axes in the CSV's units, from its sidecar).
# Usage: scripts/plot.sh DIR [--plot-format svg]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:?usage: scripts/plot.sh DIR [--plot-format svg]}
shift
csvs=()
for csv in "$dir"/*.csv; do
  head -1 "$csv" | grep -q quat_norm && csvs+=("$csv")   # trajectories only (not trial measurements)
done
[[ ${#csvs[@]} -gt 0 ]] || { echo "plot.sh: no trajectory CSV in $dir"; exit 0; }
build/apps/subsim plot "$@" "${csvs[@]}" > /dev/null
echo "plot.sh: ${#csvs[@]} plots in $dir"
