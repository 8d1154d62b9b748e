#!/usr/bin/env bash
# Plots every trajectory CSV in a folder with gnuplot: track (x, y), depth, angles and speed,
# one PNG per CSV. Usage: scripts/plot.sh DIR
set -euo pipefail
dir=${1:?usage: scripts/plot.sh DIR}
command -v gnuplot >/dev/null || { echo "plot.sh: gnuplot not found" >&2; exit 1; }
for csv in "$dir"/*.csv; do
  head -1 "$csv" | grep -q quat_norm || continue   # trajectories only (not trial measurements)
  png=${csv%.csv}.png
  gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1200,800 noenhanced
set output '${png}.tmp'
set multiplot layout 2,2 title '$(basename "$csv" .csv)'
set key autotitle columnhead
set grid
set title 'track'; set xlabel 'y'; set ylabel 'x'
plot '$csv' using 3:2 with lines title 'x(y)'
set title 'depth'; set xlabel 't (s)'; set ylabel 'z'; set yrange [*:*] reverse
plot '$csv' using 1:4 with lines title 'z'
set yrange [*:*] noreverse
set title 'angles (deg)'; set ylabel 'deg'
plot '$csv' using 1:5 with lines title 'phi', '' using 1:6 with lines title 'theta', '' using 1:7 with lines title 'psi', '' using 1:15 with lines title 'rudder'
set title 'speed'; set ylabel 'speed units'
plot '$csv' using 1:8 with lines title 'u', '' using 1:9 with lines title 'v', '' using 1:10 with lines title 'w'
unset multiplot
GP
  mv "${png}.tmp" "$png"
done
echo "plot.sh: $(ls "$dir"/*.png | wc -l) plots in $dir"
