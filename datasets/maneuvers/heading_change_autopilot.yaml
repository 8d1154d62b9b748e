# Heading change by autopilot: from a steady 0.3 L/s run (the design speed where the vehicle
# states one), the heading command steps by 90 deg at 10 s; the heading autopilot flies it while
# the depth autopilot holds the starting depth, on the vehicle's gains (autopilot_gains) or the
# tuning rule of docs/maneuvers.md. Metrics: the heading overshoot, the time to 90 % of the
# change and the largest roll.
name: heading_change_autopilot
description: heading command +90 deg at 10 s by the heading autopilot, depth held, from 0.3 L/s, 120 s
duration: 120
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0
  z: 30.0
  rpm: steady
autopilot:
  rate: 10
  heading: {target: [[0, 0], [10, 0], [10, 90]]}
  depth: {target_lengths: [[0, 0]]}
