# 20-20 zig-zag: rudder +20 deg, flipped at each 20 deg heading change (spec §9.4), from a
# steady run at 0.3 vehicle lengths per second (this project's choice).
name: zigzag20
description: 20-20 zig-zag from a steady 0.3 L/s run, 120 s
duration: 120
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 30.0
  rpm: steady
events:
  - {type: zigzag, rudder: 20, heading: 20, start: 2}
