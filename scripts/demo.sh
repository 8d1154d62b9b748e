#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the dependencies, builds in Release and runs the demo on the shipped data: the thesis
# maneuvers in both models (subsim thesis-report: claims, figures, listing differences), the
# integrator verification on one of them, a fit of 12 coefficients to synthetic trials and its
# prediction of a maneuver it never saw, a fit
# to a log in a vehicle's own format, two sensitivity studies, and the
# other shipped maneuvers on the representative UUV and NPS AUV II, written to demo_out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh demo
scripts/build.sh demo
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
# A fit: three synthetic NPS AUV II trials (the shipped sensor suite), 12 derivatives from a start
# up to 30 % off; the report gives each estimate with its σ against the known truth.
trials=""
for m in turning_circle zigzag20 depth_change; do
  $bin synthesize --vehicle nps_auv2 --maneuver "$m" --duration 60 --seed 11 --out "$out/trial_$m.csv"
  trials="$trials --trial $m=$out/trial_$m.csv"
done
$bin fit --vehicle nps_auv2 $trials --free YVU,YRU,NVU,NRU,ZWU,ZQU,MWU,MQU,YDR,NDR,ZDSS,MDSS \
    --set vehicle.coefficients.YVU=-0.13 --set vehicle.coefficients.NRU=-0.0112 \
    --set vehicle.coefficients.MQU=-0.0884 --set vehicle.coefficients.ZWU=-0.21 \
    --set vehicle.coefficients.NDR=-0.0169 --set vehicle.coefficients.MWU=0.07 \
    --sensors ins_dvl_depth --duration 60 --out "$out/fit_nps_auv2"
echo
# The fit carried to a maneuver it never saw: the 10/10 zig-zag's bands and metric spreads.
$bin predict --fit "$out/fit_nps_auv2" --maneuver zigzag10 --samples 200 --out "$out/predict_zigzag10"
echo
# A fit on a log in a vehicle's own format (names, units, clock, wrapped heading, spikes, a
# current, two rudder fins; synthetic, so the truth is known): docs/fitting.md, "Fitting a real log".
$bin fit --config datasets/fits/nps_auv2_foreign_log.yaml --out "$out/fit_foreign_log"
echo
# Sensitivity: which coefficients move the NPS turning circle (one at a time, ±10 %), and the
# Sobol indices of the augmented ±15° turn for the race-rudder and damping coefficients.
$bin sensitivity --vehicle nps_auv2 --maneuver turning_circle --method oat --out "$out/sensitivity_turning_circle"
$bin sensitivity --vehicle uuv_representative --maneuver turn15 --model augmented --method sobol \
    --params YDRE3,NDRE3,YDRE,NDRE,KFWD,YRU,NRU,YVU,NVU,XVR --samples 256 --out "$out/sensitivity_turn15"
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
echo "demo: outputs in $out/ (thesis report: $out/thesis/summary.md, verification: $out/verify_zigzag10/report.md, fit: $out/fit_nps_auv2/report.md, prediction: $out/predict_zigzag10/report.md, sensitivity: $out/sensitivity_*/report.md)"
