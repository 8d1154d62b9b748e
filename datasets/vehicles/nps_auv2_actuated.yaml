# NPS AUV II with its published actuator limits, for trials flown as a real vehicle flies them
# (the autopilot maneuvers of docs/maneuvers.md). Everything as nps_auv2.yaml, which keeps the
# commanded angles of the published runs (Healey & Lienard 1993) so that it reproduces them.
# Limits: MSS npsauv.m (Fossen, rev. 2025-06-05; docs/spec/reference_data.md §2):
# |δ| <= 20 deg on the rudder, stern and bow planes, n <= 1500 rpm, a first-order lag of 0.1 s
# on the surfaces. No rate limit is published.
extends: nps_auv2.yaml
name: nps_auv2_actuated
description: NPS AUV II with the published actuator limits (20 deg, 0.1 s lag, 1500 rpm)
actuators:
  rudder: {max: 20, lag: 0.1}
  stern_planes: {max: 20, lag: 0.1}
  bow_planes: {max: 20, lag: 0.1}
  shaft: {max: 1500}
