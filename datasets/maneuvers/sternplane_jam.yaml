# Stern-plane dive jam with a recovery sequence (thesis §2.2): at 0.4 lengths/s (9.95 kt on
# uuv_representative) the stern planes jam at
# 20 deg dive (t = 2..3 s). Recovery from t = 5 s: rudder hard over to 30 deg (snap roll turns the
# motion towards the horizontal), rpm reversed to the steady value astern over 5 s, and a
# forward ballast blow of 1 % of the weight 0.357 lengths forward of the CG (15 ft on
# uuv_representative) at t = 6 s. The numbers are
# this project's choice (the thesis gives the sequence, not values).
name: sternplane_jam
description: stern planes jam 20 deg dive at 0.4 L/s; rudder 30 deg, rpm reversed, forward blow
duration: 60
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.4   # 9.95 kt on uuv_representative
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 300.0
  rpm: steady
controls:
  stern_planes: [[0, 0], [2, 0], [3, 20]]
  rudder: [[0, 0], [5, 0], [6, 30]]
propulsion:
  command: rpm_ratio
  table: [[0, 1.0], [5, 1.0], [10, -1.0]]
buoyancy_steps:
  - {t: 6.0, fraction_of_weight: 0.01, at: {from: cg, offset_lengths: [0.357, 0.0, 0.0]}}
