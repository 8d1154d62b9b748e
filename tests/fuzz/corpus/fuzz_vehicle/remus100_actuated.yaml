# REMUS 100 (Prestero 2001 Appendix-B set) with its published actuator limits, for trials flown
# as a real vehicle flies them (the autopilot maneuvers of docs/maneuvers.md). Everything as
# remus100.yaml, which keeps the commanded angles of Prestero's runs so that it reproduces them.
# Limits: fin deflection ±13.6 deg (Prestero 2001, Table 2.2; reference_data.md §1.2); a
# first-order fin lag of 0.1 s (PythonVehicleSimulator remus100.py, T_δ = 0.1 s; §1.4). The
# thruster is constant-coefficient at 1500 rpm here, so no shaft limit applies.
extends: remus100.yaml
name: remus100_actuated
description: REMUS 100 with the published fin limits (13.6 deg, 0.1 s lag)
actuators:
  rudder: {max: 13.6, lag: 0.1}
  stern_planes: {max: 13.6, lag: 0.1}
