# Depth change: from a steady 0.3 L/s run, stern planes +10 deg (trailing edge down: bow down in the
# DTNSRDC convention) from t = 5 s, checked with -5 deg at t = 20 s and neutral at t = 30 s.
# Open loop; the timing is this project's choice.
name: depth_change
description: stern planes +10 deg at 5 s, -5 deg at 20 s, 0 at 30 s, from 0.3 L/s, 90 s
duration: 90
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 30.0
  rpm: steady
controls:
  stern_planes: [[0, 0], [5, 0], [6, 10], [20, 10], [21, -5], [30, -5], [31, 0]]
