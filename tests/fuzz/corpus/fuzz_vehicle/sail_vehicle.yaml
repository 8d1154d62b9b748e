# uuv_representative with a sail, for the vortex tests (sail numbers are test values, not data).
extends: ../../datasets/vehicles/uuv_representative.yaml
name: sail_test
sail_vortex:
  x_fw: 8.0
  z_fw: -3.5
  x25: 8.3
  x_vend: -16.0
  x_tail: -18.5
  start1: 0.6
  start2: -0.8
  beta_st_deg: 8.0
  z_hcl: -1.0
  cl_bar: 0.002
coefficients:
  KI: 1.0e-4
