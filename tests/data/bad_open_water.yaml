extends: minimal_vehicle.yaml
propulsion:
  rihsim:
    # J = 0 twice: two rows at JB = 1, a non-monotonic table that also spans JB = -1 (J = -0.0).
    open_water: [[-0.0, -0.3, -0.4], [0, 0.45, 0.67], [0, 0.40, 0.60], [1, 0.03, 0.09]]
