extends: minimal_vehicle.yaml
hull:
  offsets:
    - [0.0, 0.25, 0.25]
    - [3.0, 0.25, 0.25]
    - [2.0, 0.25, 0.25]
