# SPDX-License-Identifier: BSD-3-Clause
"""fit() against `subsim fit`, its fitted vehicle against a fresh simulation, and a twin fitted
from in-memory data."""
import numpy as np
import pytest

import subsim


def test_fit_is_the_clis(trial, cli_report):
    v = subsim.load_vehicle("nps_auv2")
    log = trial("nps_auv2_zigzag20.csv")
    f = subsim.fit(v, trials={"zigzag20": log}, free=["YVU", "NRU", "NDR"], sensors="ins_dvl_depth", duration=40)
    ref = cli_report("fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + log, "--free", "YVU,NRU,NDR",
                     "--sensors", "ins_dvl_depth", "--duration", 40)
    assert f.converged and ref["converged"]
    for c in ref["coefficients"]:
        assert f.estimates[c["name"]] == pytest.approx(c["estimate"], rel=1e-12)
        assert f.sigma[c["name"]] == pytest.approx(c["std_error"], rel=1e-9)
    assert f.goodness_of_fit["cost_per_residual"] == pytest.approx(ref["goodness_of_fit"]["cost_per_residual"],
                                                                    rel=1e-9)
    np.testing.assert_allclose(f.correlation, np.array(ref["correlation"]), rtol=1e-9, atol=1e-12)
    assert f.report["schema"] == ref["schema"] and f.report["subsim_version"] == subsim.__version__
    assert f.correlation.shape == (3, 3) and np.allclose(np.diag(f.correlation), 1)


def test_the_fitted_vehicle_reproduces_the_fitted_curve(trial):
    v = subsim.load_vehicle("nps_auv2")
    v.coefficients["NRU"] = 0.8 * v.coefficients["NRU"]  # the log is of the file's vehicle
    f = subsim.fit(v, {"zigzag20": trial("nps_auv2_zigzag20.csv")}, free=["NRU", "NDR"], sensors="ins_dvl_depth",
                   duration=30)
    fv = f.fitted_vehicle
    for n in ("NRU", "NDR"):
        assert fv.coefficients[n] == f.estimates[n]  # 17 digits through the override
    t, measured, initial, fitted = f.curves["zigzag20"]["psi"]
    run = subsim.simulate(fv, "zigzag20", duration=30, output_dt=0.05)
    ok = ~np.isnan(fitted)
    assert ok.sum() > 100
    np.testing.assert_allclose(np.interp(t[ok], run["t"], run["psi"]), fitted[ok], rtol=0, atol=1e-6)
    assert np.nanstd(measured - fitted) < np.nanstd(measured - initial)


def test_a_twin_from_in_memory_data_is_recovered():
    truth = subsim.load_vehicle("nps_auv2")
    m = subsim.load_maneuver("zigzag20", truth, {"duration": 40})
    t = subsim.simulate(truth, m, output_dt=0.25)
    data = {c: t[c] for c in ("t", "psi", "r", "y", "v")}
    start = truth.copy()
    start.coefficients["NRU"] = 0.8 * truth.coefficients["NRU"]
    start.coefficients["NDR"] = 1.2 * truth.coefficients["NDR"]
    f = subsim.fit(start, [(m, data)], free={"NRU": {}, "NDR": {"lower": -0.05, "upper": 0}},
                   sigma={"psi": 0.1, "r": 0.05, "y": 0.1, "v": 0.01})
    assert f.converged
    for n in ("NRU", "NDR"):
        assert f.initial[n] == start.coefficients[n]
        assert f.estimates[n] == pytest.approx(truth.coefficients[n], rel=1e-6)
    assert f.cost_final < 1e-10 * f.cost_initial


def test_a_fit_needs_free_coefficients_it_knows(trial):
    v = subsim.load_vehicle("nps_auv2")
    with pytest.raises(ValueError, match="NOPE"):
        subsim.fit(v, {"zigzag20": trial("nps_auv2_zigzag20.csv")}, free=["NOPE"])
    with pytest.raises(ValueError, match="no free coefficient"):
        subsim.fit(v, {"zigzag20": trial("nps_auv2_zigzag20.csv")}, free=[])


def _remus_twin(tmp_path):
    """REMUS 100's geometry estimate (written to tmp_path), the published vehicle, a 30 s zig-zag
    and its exact psi, r and v."""
    est, estimates, _ = subsim.estimate("remus100", tmp_path / "remus_est.yaml")
    truth = subsim.load_vehicle("remus100")
    m = subsim.load_maneuver("zigzag20", truth, {"duration": 30})
    t = subsim.simulate(truth, m, output_dt=0.25)
    return est, estimates, truth, m, {c: t[c] for c in ("t", "psi", "r", "v")}


def test_priors_from_an_estimated_vehicle(tmp_path):
    est, estimates, truth, m, data = _remus_twin(tmp_path)
    f = subsim.fit(truth, [(m, data)], free=["YVU", "NDR"], priors_from=tmp_path / "remus_est.yaml",
                   sigma={"psi": 0.1, "r": 0.05, "v": 0.01})
    for c in f.report["coefficients"]:
        assert c["prior"]["mean"] == est.coefficients[c["name"]]  # the file's value (10 digits)
        assert c["prior"]["mean"] == pytest.approx(estimates[c["name"]][0], rel=1e-9)
        assert c["prior"]["sigma"] > 0 and "SUBOFF" in c["prior"]["source"]
    with pytest.raises(ValueError, match="no `priors:`"):
        subsim.fit(truth, [(m, data)], free=["YVU"], priors_from="remus100", sigma={"psi": 0.1})


def test_start_from_an_estimated_vehicle(tmp_path):
    """start_from= is --start-from: the free coefficients start at the file's values, the fixed
    part stays the vehicle's; a file of another reference length is refused."""
    est, _, truth, m, data = _remus_twin(tmp_path)
    f = subsim.fit(truth, [(m, data)], free=["YVU", "NDR"], start_from=tmp_path / "remus_est.yaml",
                   sigma={"psi": 0.1, "r": 0.05, "v": 0.01}, max_iterations=0)
    assert f.initial == {n: est.coefficients[n] for n in ("YVU", "NDR")}
    with pytest.raises(ValueError, match="another reference length"):
        subsim.fit(subsim.load_vehicle("nps_auv2"), [("zigzag20", data)], free=["YVU"],
                   start_from=tmp_path / "remus_est.yaml", sigma={"psi": 0.1})


def test_a_fit_file_runs_as_the_command_line_runs_it(tmp_path, trial, cli_report):
    """fit_file takes every key of a fit file (set, duration, cross_validate, ...) and gives the
    command line's estimates and cross-validation."""
    cfg = tmp_path / "fit.yaml"
    cfg.write_text("vehicle: nps_auv2\nsensors: ins_dvl_depth\nduration: 40\ncross_validate: true\n"
                   "set: [vehicle.coefficients.NRU=-0.0125]\nfree: [YVU, NRU, NDR]\ntrials:\n"
                   "  - {maneuver: zigzag20, data: %s}\n  - {maneuver: turning_circle, data: %s}\n"
                   % (trial("nps_auv2_zigzag20.csv"), trial("nps_auv2_turning_circle.csv")))
    f = subsim.fit_file(cfg)
    ref = cli_report("fit", "--config", cfg)
    for c in ref["coefficients"]:
        assert f.estimates[c["name"]] == pytest.approx(c["estimate"], rel=1e-12)
    py_cv, cli_cv = f.report["cross_validation"], ref["cross_validation"]
    assert len(py_cv) == len(cli_cv) > 0 and {c["left_out"] for c in py_cv} == {"zigzag20", "turning_circle"}
    for a, b in zip(py_cv, cli_cv):
        assert (a["left_out"], a["channel"], a["samples"]) == (b["left_out"], b["channel"], b["samples"])
        assert a["rms_predicted"] == pytest.approx(b["rms_predicted"], rel=1e-9)
    assert f.fitted_vehicle.coefficients["NRU"] == pytest.approx(f.estimates["NRU"], rel=1e-12)


def test_the_summary_is_what_the_command_line_prints(trial, run_cli, tmp_path):
    """summary() prints what `subsim fit` prints after its report (the verdict, its reasons and
    each estimate with σ, prior and determination); table() holds the report's coefficients."""
    v = subsim.load_vehicle("nps_auv2")
    log = trial("nps_auv2_zigzag20.csv")
    f = subsim.fit(v, {"zigzag20": log}, free={"YVU": {}, "NRU": {"prior_mean": -0.016, "prior_sigma": 0.004},
                                               "NDR": {}}, sensors="ins_dvl_depth", duration=40)
    cfg = tmp_path / "fit.yaml"
    cfg.write_text("vehicle: nps_auv2\nsensors: ins_dvl_depth\nduration: 40\nfree:\n  - YVU\n"
                   "  - {name: NRU, prior: {mean: -0.016, sigma: 0.004}}\n  - NDR\n"
                   "trials:\n  - {maneuver: zigzag20, data: %s}\n" % log)
    out = run_cli("fit", "--config", cfg, "--no-plots", "--out", tmp_path / "r").stdout.splitlines()
    mine = f.summary().splitlines()
    assert mine[0] == out[0].split("; report in")[0]
    assert mine[1:] == out[1:]
    rows = {r["name"]: r for r in f.table()}
    assert list(rows) == ["YVU", "NRU", "NDR"]
    assert rows["NRU"]["prior_sigma"] == 0.004 and rows["YVU"]["prior_sigma"] != rows["YVU"]["prior_sigma"]
    assert rows["NDR"]["ci95_low"] < rows["NDR"]["estimate"] < rows["NDR"]["ci95_high"]
    assert all(r["determined"] for r in rows.values())
