# Fit file: NPS AUV II lateral derivatives from the shipped synthetic trials (docs/fitting.md).
#   build/apps/subsim fit --config datasets/fits/nps_auv2_lateral.yaml --out fit_out
vehicle: nps_auv2
sensors: ins_dvl_depth          # σ of every channel from the suite that made the data
free:
  - {name: YVU, initial: -0.13, lower: -0.5, upper: 0.0}
  - {name: YRU, initial: 0.021}
  - NVU
  - {name: NRU, initial: -0.0112, prior: {mean: -0.016, sigma: 0.004}}
  - YDR
  - {name: NDR, initial: -0.0169}
trials:
  - {maneuver: turning_circle, data: ../trials/nps_auv2_turning_circle.csv}
  - {maneuver: zigzag20, data: ../trials/nps_auv2_zigzag20.csv}
