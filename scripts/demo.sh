#!/usr/bin/env bash
# Installs the dependencies, builds in Release and runs the demo on the shipped data: the thesis
# maneuvers in both models (subsim thesis-report: claims, figures, listing differences) and the
# other shipped maneuvers on the representative UUV and NPS AUV II, written to demo_out/.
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
$bin thesis-report --vehicle uuv_representative --out "$out/thesis"
echo
$bin verify --vehicle uuv_representative --maneuver zigzag10 --model augmented \
    --params YDRE,NDRE3,KFWD,YRU --out "$out/verify_zigzag10"
echo
for m in turning_circle depth_change sternplane_jam; do
  $bin simulate --vehicle uuv_representative --maneuver "$m" --out "$out/uuv_representative_$m.csv"
done
for m in turning_circle zigzag20 depth_change; do
  $bin simulate --vehicle nps_auv2 --maneuver "$m" --out "$out/nps_auv2_$m.csv"
done
if command -v gnuplot >/dev/null; then
  scripts/plot.sh "$out"
fi
echo "demo: outputs in $out/ (thesis report: $out/thesis/summary.md, verification: $out/verify_zigzag10/report.md)"
