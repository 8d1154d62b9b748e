vehicle: nps_auv2
sensors: ins_dvl_depth
sigma: {psi: 0.1}
model: revised
duration: 60
huber: 1.5
max_iterations: 50
free:
  - {name: YVU, initial: -0.13, lower: -0.5, upper: 0.0}
  - {name: NRU, prior: {mean: -0.016, sigma: 0.004}}
  - NVU
ties:
  - {coefficient: ZWU, to: YVU, factor: 1.0}
bias: [psi, z]
initial_state: [u, r]
multistart: 4
seed: 2
cross_validate: true
trials:
  - maneuver: turning_circle
    data: a.csv
  - maneuver: zigzag20
    data: b.csv
    format:
      time_column: time_s
      time_offset: -100.0
      columns:
        heading_rad: {channel: psi, scale: 57.29577951308232}
        depth_up_m: {channel: z, scale: -1.0, offset: 2}
