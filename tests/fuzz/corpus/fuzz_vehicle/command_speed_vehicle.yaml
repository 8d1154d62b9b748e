# minimal_vehicle with Feldman's command-speed propulsion coefficients (test values).
extends: minimal_vehicle.yaml
propulsion:
  rihsim:
    command_speed:
      a: [-0.004, -0.003, -0.002, -0.001]
      b: [0.001, 0.002, 0.003, 0.004]
      c: [0.0030, 0.0025, 0.0020, 0.0015]
      eta_divisions: [1.5, 1.0, 0.5]
      delta_x: [0.0001, 0.02, 2.0]
      eta_c: [1.0, 0.04, -2.0, 1.0]
