# Depth change by autopilot (the submarine trial of a commanded depth change): from a steady
# 0.3 L/s run at 30 (m or ft), the depth command steps to 30 + 2 L at 10 s; the depth-via-pitch
# autopilot (pitch limited to 15 deg) flies it on the vehicle's gains (autopilot_gains) or the
# tuning rule of docs/maneuvers.md; the heading autopilot holds the course. Metrics: the
# overshoot, the time to 90 % of the change and the largest pitch.
name: depth_change_autopilot
description: depth command +2 L at 10 s by the depth/pitch autopilot, heading held, from 0.3 L/s, 150 s
duration: 150
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0
  z: 30.0
  rpm: steady
autopilot:
  rate: 10
  depth: {target_lengths: [[0, 0], [10, 0], [10, 2]], pitch_limit: 15}
  heading: {target: [[0, 0]]}
