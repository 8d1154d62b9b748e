# 10/10 vertical zig-zag (the vertical overshoot maneuver, the zig-zag's analogue in the vertical
# plane): from a steady 0.3 L/s run the stern planes go to +10 deg at 2 s and are reversed each
# time the pitch has changed by 10 deg from its initial value. The rudder is held at zero.
# Metrics: the pitch overshoots, the depth overshoot after the first reversal, the period and
# the time to the first check (docs/sensitivity.md). Started deep so that it has room.
name: vertical_zigzag10
description: 10/10 vertical zig-zag (stern planes ±10 deg, reversed at ±10 deg pitch) from 0.3 L/s, 120 s
duration: 120
dt: 0.05
output_dt: 0.25
initial:
  u_lengths_per_s: 0.3
  u_design_fraction: 1.0
  z: 100.0
  rpm: steady
events:
  - {type: vertical_zigzag, stern_planes: 10, pitch: 10, start: 2}
