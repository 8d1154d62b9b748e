#!/usr/bin/env bash
# Installs the dependencies, builds in Release and runs the demo on the shipped data:
# every shipped maneuver on the representative thesis-scale UUV and the NPS AUV II, written to
# demo_out/ (CSV trajectories and their plots when gnuplot is available).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
out=${1:-demo_out}
mkdir -p "$out"
bin=build/apps/subsim
$bin vehicles
echo
$bin describe --vehicle uuv_representative
echo
for m in buoyant_rise heavy_sink turn15 zigzag10 crashback turning_circle depth_change sternplane_jam; do
  $bin simulate --vehicle uuv_representative --maneuver "$m" --out "$out/uuv_representative_$m.csv"
done
for m in turning_circle zigzag20 depth_change; do
  $bin simulate --vehicle nps_auv2 --maneuver "$m" --out "$out/nps_auv2_$m.csv"
done
if command -v gnuplot >/dev/null; then
  scripts/plot.sh "$out"
fi
echo "demo: outputs in $out/"
