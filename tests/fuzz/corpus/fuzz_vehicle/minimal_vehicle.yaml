# A small valid vehicle for the bad-input tests: each bad_*.yaml breaks one thing.
name: minimal
description: test vehicle
units: si
length: 5.0
mass:
  weight: 50000.0
  buoyancy: 50000.0
  cg: [0.0, 0.0, 0.05]
  cb: [0.0, 0.0, 0.0]
  inertia: {ixx: 2000.0, iyy: 13000.0, izz: 13000.0}
geometry:
  x_stern: -2.3
  x_forward: 2.5
hull:
  offsets:
    - [0.0, 0.25, 0.25]
    - [2.5, 0.25, 0.25]
    - [5.0, 0.25, 0.25]
propulsion:
  model: rihsim
  x_prop: -2.5
  rihsim:
    diameter: 0.6
    shaft_inertia: 1.0
    open_water: [[0.0, 0.45, 0.67], [0.5, 0.27, 0.43], [1.0, 0.03, 0.10], [-0.0, -0.3, -0.45]]
    self_propulsion: [[0, 0, 0, 0], [2, 100, 1.0, 1.3], [4, 200, 8.0, 10.4]]
coefficients:
  XUDOT: -7.6e-3
  YVDOT: -5.5e-2
  ZWDOT: -2.4e-1
  KPDOT: -1.0e-3
  MQDOT: -1.7e-2
  NRDOT: -3.4e-3
  YVU: -1.0e-1
  YRU: 3.0e-2
  ZWU: -3.0e-1
  ZQU: -1.4e-1
  KPU: -1.1e-2
  MWU: 1.0e-1
  MQU: -6.8e-2
  NVU: -7.4e-3
  NRU: -1.6e-2
  YDR: 2.7e-2
  NDR: -1.3e-2
