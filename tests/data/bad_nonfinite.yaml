extends: minimal_vehicle.yaml
coefficients:
  YRU: .nan
