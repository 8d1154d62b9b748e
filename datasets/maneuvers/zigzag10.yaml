# 10-10 zig-zag (thesis §4.5.2, spec §10.4): rudder +10 deg, flipped automatically each time
# the heading change from the initial heading reaches 10 deg (spec §9.4; the flip is located in
# time in the consistent mode). Speed not stated (AMBIG-46): 0.4 lengths/s (9.95 kt on uuv_representative) at the steady rpm, 100 s.
name: zigzag10
description: 10-10 zig-zag from a steady 0.4 L/s run, 100 s
duration: 100
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.4   # 9.95 kt on uuv_representative
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 100.0
  rpm: steady
events:
  - {type: zigzag, rudder: 10, heading: 10, start: 0}
