# SPDX-License-Identifier: BSD-3-Clause
"""Every figure type renders, in PNG and SVG (--plot-format svg), with axis labels that carry units,
tracks at equal scale, headings on their own panel, and legends outside the data. The labels are
read from the gnuplot script and found again in the rendered SVG."""
import html
import os
import re
import shutil
import subprocess

import pytest

import subsim

pytestmark = pytest.mark.skipif(shutil.which("gnuplot") is None, reason="gnuplot not installed")

UNITLESS = {"coefficient", "number of runs"}


def quoted(line, key):
    m = re.match(r"\s*set %s\s+(['\"])(.*)\1\s*$" % key, line)
    return m.group(2) if m else None


def figures(script):
    """[(output, [(xlabel, ylabel, title, size_ratio, key_ok, plot line)])] from a gnuplot script."""
    out, current = [], None
    state = {"xlabel": "", "ylabel": "", "title": "", "ratio": False, "key": False}
    for line in script.splitlines():
        for k in ("xlabel", "ylabel", "title"):
            v = quoted(line, k)
            if v is not None:
                state[k] = v
            if re.match(r"\s*unset %s\b" % k, line):
                state[k] = ""
        if re.match(r"\s*set size ratio -1", line):
            state["ratio"] = True
        if re.match(r"\s*set size noratio", line):
            state["ratio"] = False
        if re.match(r"\s*set key\b", line):
            state["key"] = bool(re.search(r"\b(below|outside)\b", line))
        if re.match(r"\s*unset key\b", line):
            state["key"] = True
        m = re.match(r"\s*set output\s+'([^']*)'", line)
        if m:
            current = (m.group(1).replace(".tmp", ""), [])
            out.append(current)
        if re.match(r"\s*plot\b", line):
            assert current, "a plot before any output"
            current[1].append(dict(state, plot=line))
    return out


def check(folder, script_name="plots.gp", ext="svg", expect=None):
    with open(os.path.join(folder, script_name)) as f:
        script = f.read()
    figs = figures(script)
    assert figs, "no figure in %s" % script_name
    names = []
    for image, plots in figs:
        assert image.endswith("." + ext), image
        path = os.path.join(folder, image)
        assert os.path.getsize(path) > 2000, image
        text = html.unescape(open(path, errors="replace").read()) if ext == "svg" else None
        for p in plots:
            for axis in ("xlabel", "ylabel"):
                label = p[axis]
                assert label, "%s: a panel without a %s: %s" % (image, axis, p["plot"][:80])
                assert "(" in label or label in UNITLESS, "%s: %s without a unit: %r" % (image, axis, label)
                if text is not None:
                    assert label in text, "%s: %r not drawn" % (image, label)
            assert p["key"], "%s: a legend inside the data (set key below, outside, or unset)" % image
        names.append(os.path.basename(image))
    if expect:
        assert set(expect) <= set(names), (expect, names)
    return figs, script


def run(run_cli, *args):
    run_cli(*args)


def test_trajectory_figure(run_cli, tmp_path):
    csv = tmp_path / "tc.csv"
    run_cli("simulate", "--vehicle", "nps_auv2", "--maneuver", "turning_circle", "--out", csv)
    for fmt in ("png", "svg"):
        p = run_cli("plot", csv, "--plot-format", fmt)
        assert p.stdout.strip() == str(tmp_path / ("tc." + fmt))
    svg = html.unescape((tmp_path / "tc.svg").read_text())
    for label in ("east y (m)", "north x (m)", "heading psi (deg)", "depth z (m)", "velocity (m/s)", "time t (s)"):
        assert label in svg, label
    assert (tmp_path / "tc.png").read_bytes()[:4] == b"\x89PNG"
    # without a sidecar the units must be given
    (tmp_path / "tc.csv.schema.json").unlink()
    p = run_cli("plot", csv, check=False)
    assert p.returncode == 2 and "--units" in p.stderr
    run_cli("plot", csv, "--units", "si")


def test_the_trajectory_script_draws_the_track_at_equal_scale(run_cli, tmp_path):
    # the script subsim plot feeds gnuplot is the library's trajectory_plot_script; the thesis
    # report's is written out, and both put the track under `set size ratio -1`
    run_cli("thesis-report", "--plot-format", "svg", "--out", tmp_path / "thesis")
    figs, script = check(str(tmp_path / "thesis"), expect=["turn15.svg", "crashback.svg", "buoyant_rise.svg"])
    for image, plots in figs:
        track = [p for p in plots if p["title"].startswith(("track", "depth and forward"))]
        assert len(track) == 1 and track[0]["ratio"], image
        others = [p for p in plots if p is not track[0]]
        assert not any(p["ratio"] for p in others), image
        # the heading alone on its panel (never beside the bounded angles)
        for p in plots:
            cols = re.findall(r"using 1:(\d+)", p["plot"])
            if "7" in cols:  # psi is column 7
                assert set(cols) == {"7"}, (image, p["title"])


def test_fit_figures(run_cli, tmp_path, trial):
    run_cli("fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + trial("nps_auv2_zigzag20.csv"), "--free",
            "NRU,NDR", "--sensors", "ins_dvl_depth", "--duration", 30, "--plot-format", "svg", "--out", tmp_path / "fit")
    figs, _ = check(str(tmp_path / "fit"), expect=["fit_zigzag20.svg"])
    assert len(figs[0][1]) == 13  # a panel per channel, each labelled


def test_verify_figures_state_the_slope(run_cli, tmp_path):
    run_cli("verify", "--vehicle", "uuv_representative", "--maneuver", "zigzag10", "--params", "", "--plot-format",
            "svg", "--out", tmp_path / "v")
    figs, script = check(str(tmp_path / "v"), expect=["convergence.svg", "work_precision.svg"])
    title = [p for image, plots in figs if image == "convergence.svg" for p in plots][0]["title"]
    assert "observed slope" in title
    import json
    rep = json.load(open(tmp_path / "v" / "report.json"))
    assert "%.2f" % rep["rk4_observed_slope"] in title and rep["rk4_slope_note"].split(":")[0][:20] in title.replace("\\n", " ")


@pytest.mark.parametrize("method", ["oat", "local", "morris", "sobol"])
def test_sensitivity_figures(run_cli, tmp_path, method):
    run_cli("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--method", method, "--params",
            "NDR,NRU,YVU", "--samples", 32, "--replicates", 4, "--trajectories", 4, "--duration", 60, "--plot-format", "svg",
            "--out", tmp_path / "s")
    check(str(tmp_path / "s"), expect=["overshoot1.svg"] + (["local_series.svg"] if method == "local" else []))


def test_predict_figures(run_cli, tmp_path, trial):
    run_cli("fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + trial("nps_auv2_zigzag20.csv"), "--free",
            "NRU,NDR", "--sensors", "ins_dvl_depth", "--duration", 30, "--no-plots", "--out", tmp_path / "fit")
    run_cli("predict", "--fit", tmp_path / "fit", "--maneuver", "zigzag10", "--samples", 20, "--duration", 40,
            "--plot-format", "svg", "--out", tmp_path / "p")
    check(str(tmp_path / "p"), expect=["bands.svg", "metrics.svg"])


def test_png_is_the_default(run_cli, tmp_path):
    run_cli("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--method", "oat", "--params", "NDR",
            "--duration", 60, "--out", tmp_path / "s")
    check(str(tmp_path / "s"), ext="png")
    p = run_cli("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--params", "NDR",
                "--plot-format", "pdf", "--out", tmp_path / "s2", check=False)
    assert p.returncode == 2 and "--plot-format" in p.stderr and not os.path.exists(tmp_path / "s2")
