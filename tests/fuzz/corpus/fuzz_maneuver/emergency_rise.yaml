# Emergency rise: from a steady 0.3 L/s run at 30 (m or ft), a main-ballast blow adds buoyancy of
# 2 % of the weight at the centre of buoyancy at 5 s, and the pitch autopilot holds the bow up at
# 10 deg with the stern planes (the command ramps from 0 to 10 deg over 5 s); the propeller keeps
# its rpm. Metrics: the largest pitch and angle of attack, and the time to rise one length.
name: emergency_rise
description: +2 % buoyancy at 5 s, pitch held at 10 deg bow up by autopilot, from 0.3 L/s, 60 s
duration: 60
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0
  z: 30.0
  rpm: steady
buoyancy_steps:
  - {t: 5, fraction_of_weight: 0.02, at: cb}
autopilot:
  rate: 10
  pitch: {target: [[0, 0], [5, 0], [10, 10]]}
