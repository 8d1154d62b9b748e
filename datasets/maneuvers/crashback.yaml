# Crashback (thesis §4.5.3, spec §10.5): from a steady run at 0.4 lengths/s (9.95 kt on
# uuv_representative), the rpm is reversed from the steady value to the same value astern by a
# linear ramp from
# t = 5 s to t = 10 s, and the rudder is put to a fixed 5 deg at t = 5 s so that the lateral
# response shows. Duration 55 s as in the thesis. The ramp, final rpm, speed and rudder are not
# stated in the thesis (AMBIG-46) and are this project's choice.
name: crashback
description: steady rpm reversed to astern over t = 5..10 s, rudder 5 deg, 55 s
duration: 55
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.4   # 9.95 kt on uuv_representative
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 100.0
  rpm: steady
propulsion:
  command: rpm_ratio     # multiples of the initial (steady) rpm
  table: [[0, 1.0], [5, 1.0], [10, -1.0]]
controls:
  rudder: [[0, 0], [5, 0], [5, 5]]
