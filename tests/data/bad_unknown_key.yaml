extends: minimal_vehicle.yaml
mass:
  wieght: 1.0
