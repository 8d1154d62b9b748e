#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Makes datasets/trials/nps_auv2_foreign_log.csv: a synthetic NPS AUV II zig-zag rewritten as a
vehicle's own log would be (docs/fitting.md, "Fitting a real log"). SYNTHETIC DATA.

The truth run: nps_auv2 in a 0.15 m/s current setting to the north-east (0.1061 m/s north and east),
rudder ±20° held 10 s and reversed at 10°/s, sampled by the shipped suite ins_dvl_depth plus a
20 Hz rudder, seed 7. Then: other column names and units (heading in degrees wrapped to
[0, 360), depth in feet, speed in knots, roll and yaw rate in radians), the clock of the vehicle
(t + 1000 s), 1 % of the cells (every 100th) moved by +20σ of their channel, 2 % of the rows
(every 50th) missing, the rudder logged as two fins 3° apart, a byte order mark, a quoted header
field and CRLF line ends.

Usage: scripts/make_foreign_log.py [path/to/subsim]   (Debian's python3, standard library only)
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "apps", "subsim")
SIGMA = {"phi": 0.05, "theta": 0.05, "psi": 0.1, "p": 0.05, "q": 0.05, "r": 0.05, "u": 0.01, "v": 0.01,
         "w": 0.01, "z": 0.02, "x": 1.0, "y": 1.0, "rpm": 1.0}  # the suite's σ (SI vehicle)
COLUMNS = [  # (log name, subsim channel, value from the subsim value)
    ("heading_deg", "psi", lambda x: math.fmod(math.fmod(x, 360.0) + 360.0, 360.0)),
    ("depth_ft", "z", lambda x: x / 0.3048),
    ("speed_kn", "u", lambda x: x / (1852.0 / 3600.0)),
    ("sway_mps", "v", lambda x: x),
    ("heave_mps", "w", lambda x: x),
    ("roll_rad", "phi", lambda x: x * math.pi / 180),
    ("pitch_deg", "theta", lambda x: x),
    ("roll_rate_dps", "p", lambda x: x),
    ("pitch_rate_dps", "q", lambda x: x),
    ("yaw_rate_rad_s", "r", lambda x: x * math.pi / 180),
    ("north_m", "x", lambda x: x),
    ("east_m", "y", lambda x: x),
    ("shaft_rpm", "rpm", lambda x: x),
]


def main():
    with tempfile.TemporaryDirectory() as tmp:
        man, sens, raw = (os.path.join(tmp, n) for n in ("m.yaml", "s.yaml", "raw.csv"))
        with open(man, "w") as f:
            f.write("name: zigzag_in_current\nduration: 80\ndt: 0.05\noutput_dt: 0.25\n"
                    "initial: {u_lengths_per_s: 0.3, z: 30.0, rpm: steady}\n"
                    "controls:\n  rudder: [[0, 0], [2, 0], [4, 20], [12, 20], [16, -20], [24, -20], [28, 20],"
                    " [36, 20], [40, -20], [48, -20], [52, 20], [60, 20], [64, -20], [72, -20], [76, 20]]\n"
                    "current: {north: 0.1061, east: 0.1061}\n")
        with open(sens, "w") as f:
            f.write("extends: %s\nchannels:\n  dr: {rate: 20, sigma: 0}\n"
                    % os.path.join(ROOT, "datasets", "sensors", "ins_dvl_depth.yaml"))
        subprocess.run([BIN, "synthesize", "--vehicle", "nps_auv2", "--maneuver", man, "--sensors", sens,
                        "--seed", "7", "--out", raw], check=True, stdout=subprocess.DEVNULL)
        with open(raw, newline="") as f:
            rows = list(csv.DictReader(f))
    out = os.path.join(ROOT, "datasets", "trials", "nps_auv2_foreign_log.csv")
    cell = 0
    with open(out, "w", encoding="utf-8-sig", newline="") as f:
        f.write('"time_s",' + ",".join(c[0] for c in COLUMNS) + ",upper_rudder_deg,lower_rudder_deg\r\n")
        for i, row in enumerate(rows, start=1):
            if i % 50 == 17:
                continue  # a missing row
            fields = ["%.6f" % (1000.0 + float(row["t"]))]
            for name, ch, conv in COLUMNS:
                if row[ch] == "":
                    fields.append("")
                    continue
                x = float(row[ch])
                cell += 1
                if cell % 100 == 0:
                    x += 20 * SIGMA[ch]  # a spike
                fields.append("%.9g" % conv(x))
            if row["dr"] == "":
                fields += ["", ""]
            else:
                dr = float(row["dr"])
                fields += ["%.9g" % (dr + 1.5), "%.9g" % (dr - 1.5)]
            f.write(",".join(fields) + "\r\n")
    print("wrote", os.path.relpath(out, ROOT))


if __name__ == "__main__":
    main()
