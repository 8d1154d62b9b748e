# Fit file: NPS AUV II yaw derivatives from a log in the vehicle's own format (docs/fitting.md,
# "Fitting a real log"). The log is SYNTHETIC (scripts/make_foreign_log.py says how it was made),
# so the truth is known: YVU −0.1, NRU −0.016, NDR −0.013, a current of 0.1061 m/s north and east.
#   build/apps/subsim fit --config datasets/fits/nps_auv2_foreign_log.yaml --out fit_log
vehicle: nps_auv2
sensors: ins_dvl_depth        # σ of every channel
free:                        # started 20–30 % off the truth
  - {name: YVU, initial: -0.13}
  - {name: NRU, initial: -0.012}
  - {name: NDR, initial: -0.017}
huber: 1.5                    # per sample, in σ: the log has spikes
current: [north, east]        # per trial, estimated with the coefficients
trials:
  - maneuver: zigzag20        # its initial state; the logged rudder replaces its automatic zig-zag
    data: ../trials/nps_auv2_foreign_log.csv
    format:
      columns:                # CHANNEL: EXPR (or {expr, unit}); only these columns are read
        t: time_s-1000        # the vehicle's clock started 1000 s before the maneuver
        psi: heading_deg      # wrapped to [0, 360): residuals are wrapped, so it need not be unwrapped
        z: {expr: depth_ft, unit: ft}
        u: {expr: speed_kn, unit: kn}
        v: sway_mps
        w: heave_mps
        phi: {expr: roll_rad, unit: rad}
        theta: pitch_deg
        p: roll_rate_dps
        q: pitch_rate_dps
        r: {expr: yaw_rate_rad_s, unit: rad/s}
        x: north_m
        y: east_m
        rpm: shaft_rpm
        dr: 0.5*upper_rudder_deg+0.5*lower_rudder_deg   # two fins, trimmed 3° apart
