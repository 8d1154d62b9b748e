#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Builds the generated vehicle files of datasets/vehicles/ from the public data.

    python3 scripts/make_vehicles.py [--subsim build/apps/subsim]
                                              # rewrites remus100*.yaml, suboff.yaml,
                                              # uuv_representative.yaml

With a built subsim (the default path above, or --subsim), each file also gets the autopilot
gains of the tuning rule (docs/maneuvers.md) as `autopilot_gains`, from `subsim describe --json`.

Every number is either transcribed from docs/spec/reference_data.md (cited in the output
next to the value) or derived here by the arithmetic below, which the output also says. The
construction is written up in docs/vehicles.md; each source is a module of scripts/vehicle_sources/.
Plain Python, no third-party modules.
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from vehicle_sources.common import OUT  # noqa: E402
from vehicle_sources.remus100 import remus  # noqa: E402
from vehicle_sources.suboff import suboff  # noqa: E402
from vehicle_sources.uuv_representative import uuv  # noqa: E402


def add_tuned_gains(subsim, name):
    """Appends the tuning rule's gains (subsim describe --json) to a generated vehicle file."""
    path = os.path.join(OUT, name + ".yaml")
    out = subprocess.run([subsim, "describe", "--vehicle", path, "--json"], check=True,
                         capture_output=True, text=True).stdout
    tuned = json.loads(out)["autopilot_gains_tuned"]
    g = tuned["gains"]
    units = {"heading": "rad rudder / rad heading error, /s, s",
             "pitch": "rad stern plane / rad pitch error, /s, s",
             "depth": "deg pitch / length unit of depth error, /s, s"}
    lines = [f"# Autopilot gains made by the tuning rule of docs/maneuvers.md at {tuned['speed']:.4g} "
             "speed units",
             f"# (`subsim describe --vehicle {name}` prints them): used by maneuvers whose loops give "
             "none of their own.",
             "autopilot_gains:"]
    for loop in ("heading", "pitch", "depth"):
        if loop in g:
            k = g[loop]
            lines.append(f"  {loop}: {{kp: {k['kp']:.4g}, ki: {k['ki']:.4g}, kd: {k['kd']:.4g}}}"
                         f"   # {units[loop]}")
    with open(path, "a") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    subsim = os.path.join(HERE, "..", "build", "apps", "subsim")
    if "--subsim" in sys.argv:
        subsim = sys.argv[sys.argv.index("--subsim") + 1]
    remus()
    v, vr = suboff()
    uuv()
    print(f"suboff: profile volume {v:.4f} ft^3, Roddy-consistent volume {vr:.4f} ft^3")
    if os.path.exists(subsim):
        for name in ("remus100", "suboff", "uuv_representative"):
            add_tuned_gains(subsim, name)
    else:
        print(f"warning: no subsim at {subsim}: the files have no autopilot_gains "
              "(build it, or pass --subsim)", file=sys.stderr)
