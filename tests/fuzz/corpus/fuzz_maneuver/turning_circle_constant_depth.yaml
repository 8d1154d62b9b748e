# Turning circle at constant depth (ITTC 7.5-04-02-01 §2.1 in the submerged form that submarine
# trials use: the turn is flown by the helmsman's rudder while the depth is held by autopilot):
# from a steady 0.3 L/s run (the design speed where the vehicle states one), rudder 20 deg at
# 5 s; the depth and pitch autopilot holds the starting depth on the vehicle's gains
# (autopilot_gains) or, without them, on the tuning rule of docs/maneuvers.md.
name: turning_circle_constant_depth
description: rudder 20 deg at 5 s, depth held by autopilot, from 0.3 L/s, 150 s
duration: 150
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0
  z: 30.0
  rpm: steady
controls:
  rudder: [[0, 0], [5, 0], [6, 20]]
autopilot:
  rate: 10
  depth: {target: [[0, 30]]}
