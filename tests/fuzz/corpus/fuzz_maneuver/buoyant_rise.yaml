# Buoyant rise (thesis §3.3.1, spec §10.1): from rest, a +1 % buoyancy step at the CG at
# t = 0+, propeller free-wheeling (torque command 0, shaft starting at rest). The thesis runs it
# with z_G = 0.04166 ft (BG = 1/2 in) and x_G = x_B = z_B = 0, as uuv_representative has.
# Duration: not stated in the thesis (25 s are quoted); 60 s chosen here.
name: buoyant_rise
description: +1 % buoyancy at the CG from rest, propeller free-wheeling, 60 s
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
  - {t: 0.0, fraction_of_weight: 0.01, at: cg}
