vehicle: nps_auv2
sensors: ins_dvl_depth
set: [vehicle.coefficients.YRU=0.031, maneuver.initial.z=25]
loss: {kind: cauchy, scale: 2}
clip: true
current: [north, east]
sensor_positions: {z: [1.2, 0, 0.1], u: [-1, 0, 0.3]}
free: [YVU, NRU, {name: NDR, initial: -0.012, prior: {mean: -0.013, sigma: 0.002}}]
trials:
  - maneuver: zigzag20
    data: log.csv
    initial: {psi: 137.5, x: 10, y: -4}
    format:
      time_zero: first
      columns:
        t: time_s-1000
        psi: heading_deg
        z: {expr: depth_ft, unit: ft}
        dr: 0.5*upper+0.5*lower
        heading_rad: {channel: phi, scale: 57.29577951308232}
