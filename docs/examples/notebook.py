# SPDX-License-Identifier: BSD-3-Clause
"""A twin fitted and checked from Python (docs/python.md): NPS AUV II's yaw derivatives fitted to
its shipped 20/20 zig-zag log from a start 25 % off, then the fitted vehicle predicting a turning
circle it never saw. Draws measured, starting and fitted heading, and the predicted track, to
notebook.png (or the folder given as the first argument).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/notebook.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import subsim  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "."
os.makedirs(out, exist_ok=True)

truth = subsim.load_vehicle("nps_auv2")  # the log was made with the file's own coefficients
start = truth.copy()
for name in ("YVU", "NRU", "NDR"):
    start.coefficients[name] = 1.25 * truth.coefficients[name]

log = os.path.join(subsim.datasets_dir(), "trials", "nps_auv2_zigzag20.csv")
f = subsim.fit(start, {"zigzag20": log}, free=["YVU", "NRU", "NDR"], sensors="ins_dvl_depth", duration=60)
print(f.verdict)
for n in f.names:
    dev = (f.estimates[n] - truth.coefficients[n]) / f.sigma[n]
    print("%-4s start %.6g  fitted %.6g ± %.2g  truth %.6g  (%+.2f σ)" % (
        n, f.initial[n], f.estimates[n], f.sigma[n], truth.coefficients[n], dev))

# The prediction: a maneuver the fit never saw, by the true, the starting and the fitted vehicle.
turn = {name: subsim.simulate(v, "turning_circle") for name, v in
        (("truth", truth), ("start", start), ("fitted", f.fitted_vehicle))}

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
t, measured, initial, fitted = f.curves["zigzag20"]["psi"]
span = ~np.isnan(fitted)  # the fitted first 60 s of the log
t, measured, initial, fitted = t[span], measured[span], initial[span], fitted[span]
ax1.plot(t, measured, ".", ms=2, color="0.6", label="measured (zigzag20 log)")
ax1.plot(t, initial, "--", color="tab:red", label="start (25 % off)")
ax1.plot(t, fitted, "-", color="tab:blue", label="fitted")
ax1.set_xlabel("time t (s)")
ax1.set_ylabel("heading ψ (deg)")
ax1.set_title("Fit: 20/20 zig-zag")
ax1.legend(loc="best", fontsize=8)
for name, style in (("truth", "k-"), ("start", "r--"), ("fitted", "b:")):
    tr = turn[name]
    ax2.plot(tr["y"], tr["x"], style, label=name)
ax2.set_aspect("equal", adjustable="datalim")  # a track at equal scale
ax2.set_xlabel("east y (%s)" % turn["truth"].units["y"])
ax2.set_ylabel("north x (%s)" % turn["truth"].units["x"])
ax2.set_title("Prediction: turning circle")
ax2.legend(loc="best", fontsize=8)
fig.tight_layout()
path = os.path.join(out, "notebook.png")
fig.savefig(path, dpi=110)
diam = {k: np.ptp(v["y"][v["t"] > 60]) for k, v in turn.items()}
print("turning diameter: truth %.2f m, start %.2f m, fitted %.2f m" % (diam["truth"], diam["start"], diam["fitted"]))
print("wrote", path)
