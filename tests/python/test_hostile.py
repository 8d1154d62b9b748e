# SPDX-License-Identifier: BSD-3-Clause
"""The Python module against a hostile or careless caller: what the command line refuses, the
module refuses with the same rules (one validation path); Ctrl-C reaches a call on a worker
thread; text that is not UTF-8 is a ValueError, not a UnicodeDecodeError."""
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import subsim


@pytest.fixture(scope="module")
def nps():
    return subsim.load_vehicle("nps_auv2")


@pytest.fixture(scope="module")
def zz_log():
    return os.path.join(subsim.datasets_dir(), "trials", "nps_auv2_zigzag20.csv")


def test_ctrl_c_reaches_a_study_on_a_worker_thread():
    code = textwrap.dedent("""
        import sys, threading, time, subsim
        v = subsim.load_vehicle("nps_auv2")
        out = {}
        done = threading.Event()
        def work():
            t0 = time.monotonic()
            try:
                subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU", "YVU"],
                                   samples=200000, threads=1)
                out["how"] = "finished"
            except KeyboardInterrupt:
                out["how"] = "KeyboardInterrupt"
            out["seconds"] = time.monotonic() - t0
            done.set()
        th = threading.Thread(target=work)
        th.start()
        print("started", flush=True)
        # Waiting on an event, not on join(): a join interrupted by Ctrl-C may return early.
        try:
            while not done.wait(0.05):
                pass
        except KeyboardInterrupt:
            done.wait(60)
        print(out.get("how"), "%.2f" % out.get("seconds", -1), flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=90)
    assert "KeyboardInterrupt" in out, (out, err)
    assert time.monotonic() - t0 < 10, (out, err)


@pytest.mark.parametrize("free, words", [
    ({"YVU": {"lower": 1.0, "upper": -1.0}}, "must be below upper"),
    ({"YVU": {"lower": -1.0, "upper": -0.9}}, "lies outside its bounds"),
    ({"YVU": {"initial": -0.1, "lower": -0.05, "upper": 0.0}}, "lies outside its bounds"),
    ({"YVU": {"prior_mean": -0.1, "prior_sigma": 0.0}}, "prior sigma: expected a positive number"),
    ({"YVU": {"prior_mean": -0.1}}, "a prior needs both its mean and its sigma"),
    ({"YVU": {"initial": float("inf")}}, "expected a finite number"),
    ({"YVU": {"upper_bound": 1.0}}, "unknown key 'upper_bound'"),
])
def test_fit_refuses_what_the_command_line_refuses(nps, zz_log, free, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(")):
        subsim.fit(nps, {"zigzag20": zz_log}, free=free, sensors="ins_dvl_depth", duration=10)


def test_the_same_free_coefficient_rules_on_the_command_line(run_cli, zz_log, tmp_path):
    f = tmp_path / "fit.yaml"
    f.write_text("vehicle: nps_auv2\ntrials:\n  - {maneuver: zigzag20, data: %s}\n"
                 "free:\n  - {name: YVU, lower: 1.0, upper: -1.0}\n" % zz_log)
    p = run_cli("fit", "--config", f, "--out", tmp_path / "f", check=False)
    assert p.returncode == 2, p.stderr
    assert "must be below upper" in p.stderr, p.stderr


def test_infinite_values_in_in_memory_data_are_refused(nps):
    t = subsim.simulate(nps, "zigzag20", duration=10)
    data = {"t": np.asarray(t["t"]), "psi": np.asarray(t["psi"]).copy()}
    data["psi"][3] = math.inf
    with pytest.raises(ValueError, match="column 'psi', row 3 is inf"):
        subsim.fit(nps, {"zigzag20": data}, free=["YVU"], duration=10)
    data["psi"][3] = math.nan  # a missing sample is fine
    r = subsim.fit(nps, {"zigzag20": data}, free=["YVU"], duration=10, max_iterations=2)
    assert r is not None


def test_load_maneuver_names_a_missing_vehicle():
    with pytest.raises(TypeError, match="expected a subsim.Vehicle"):
        subsim.load_maneuver("zigzag20", None)


def test_text_that_is_not_utf8_is_a_value_error(tmp_path):
    f = tmp_path / "v.yaml"
    f.write_bytes(("extends: %s\nname: \"bad" % os.path.join(subsim.datasets_dir(), "vehicles", "nps_auv2.yaml")).encode()
                  + b"\xff\xfe\"\n")
    with pytest.raises(ValueError, match="not UTF-8"):
        subsim.load_vehicle(str(f))


def test_a_path_that_is_not_utf8_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="not UTF-8"):
        subsim.load_vehicle(os.fsencode(str(tmp_path)) + b"/\xff.yaml")


def test_a_folder_does_not_hide_a_shipped_name(tmp_path, monkeypatch, nps):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "zigzag20").mkdir()
    m = subsim.load_maneuver("zigzag20", nps)
    assert m is not None
    (tmp_path / "mine").mkdir()
    with pytest.raises(ValueError, match="is a folder"):
        subsim.load_maneuver("mine", nps)
