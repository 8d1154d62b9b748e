# The +-15 degree turn (thesis §4.5.1, spec §10.3): from a steady straight run, rudder +15 deg
# at t = 0+, reversed to -15 deg at t = 30 s when the turn is established. The thesis states no
# speed, rpm or timing (AMBIG-46): 0.4 lengths/s (9.95 kt on uuv_representative) at the steady rpm, steps, 60 s, chosen here.
name: turn15
description: rudder +15 deg at t = 0, -15 deg at t = 30 s, from a steady 0.4 L/s run, 60 s
duration: 60
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.4   # 16.8 ft/s = 9.95 kt on uuv_representative
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 100.0
  rpm: steady
controls:
  rudder: [[0, 15], [30, 15], [30, -15]]
