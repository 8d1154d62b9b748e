extends: minimal_vehicle.yaml
propulsion:
  rihsim:
    self_propulsion: [[0, 0, 0, 0], [4, 200, 8.0, 10.4], [2, 100, 1.0, 1.3]]
