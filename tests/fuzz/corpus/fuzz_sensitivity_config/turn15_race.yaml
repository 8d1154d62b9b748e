# A sensitivity study file (docs/sensitivity.md): the race-rudder and damping coefficients of the
# augmented ±15° turn, Sobol indices over ±20 % ranges, with bounds on the race factor.
vehicle: uuv_representative
maneuver: turn15
model: augmented
method: sobol
samples: 256
percent: 20
seed: 1
metrics: [reversal_time, speed_loss_max, turn_rate]
params:
  - YDRE3
  - NDRE3
  - YDRE
  - NDRE
  - {name: KFWD, lower: 0.08, upper: 0.16}
  - YRU
  - NRU
  - XVR
