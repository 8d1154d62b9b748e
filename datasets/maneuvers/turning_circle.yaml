# Turning circle: from a steady straight run, rudder to 20 degrees in 1 s at t = 5 s, held for
# the rest of the run. Speed and timing are this project's choice (no thesis number): 0.3 vehicle
# lengths per second suits every shipped vehicle. The propeller is held at the steady rpm of
# the initial speed. Metrics (advance, transfer, tactical diameter) are read off x, y, psi.
name: turning_circle
description: rudder 20 deg at t = 5 s from a steady 0.3 L/s run, 150 s
duration: 150
dt: 0.05
output_dt: 0.5
initial:
  u_lengths_per_s: 0.3   # 7.5 kt on uuv_representative, 1.6 m/s on nps_auv2
  u_design_fraction: 1.0  # vehicles that state a design_speed (remus100: 1.54 m/s) run at it
  z: 30.0
  rpm: steady
controls:
  rudder: [[0, 0], [5, 0], [6, 20]]
