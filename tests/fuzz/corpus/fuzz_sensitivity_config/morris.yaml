vehicle: nps_auv2
maneuver: zigzag20
method: morris
trajectories: 4
levels: 6
bootstrap: 10
threads: 1
kind: zigzag
duration: 30
params: [NRU, {name: NDR, lower: -0.02, upper: -0.01}]
