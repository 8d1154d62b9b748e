# Heavy sink (thesis §3.4, spec §10.2): from rest, buoyancy 0.5 % below the weight with the CB
# 0.25 ft forward of the CG (x_G 3 in aft of x_B) and BG = 0 (no roll restoring), propeller
# free-wheeling. The buoyancy is moved by two steps at t = 0: the vehicle's B at its CB removed,
# 0.995 W put 0.00595 vehicle lengths ahead of the CG, level with it (0.25 ft ahead on the 42 ft
# uuv_representative, as in the thesis). Duration: not stated; 60 s chosen here.
name: heavy_sink
description: buoyancy 0.995 W at x_B = x_G + 0.006 L, BG = 0, from rest, 60 s
duration: 60
dt: 0.05
output_dt: 0.5
initial:
  z: 200.0
  rpm: 0
propulsion:
  command: torque
  table: [[0, 0.0]]
buoyancy_steps:
  - {t: 0.0, fraction_of_weight: -1.0, at: cb}
  - {t: 0.0, fraction_of_weight: 0.995, at: {from: cg, offset_lengths: [0.00595, 0.0, 0.0]}}
