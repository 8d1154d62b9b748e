# SPDX-License-Identifier: BSD-3-Clause
"""Every CSV the command line writes has a sidecar NAME.csv.schema.json: a Frictionless tabular
data resource whose fields are the CSV's columns, each with a type, a unit where it has one and a
meaning, and the run's provenance (version, command line, options, every input file with its
SHA-1, checked here by hashlib)."""
import csv
import glob
import hashlib
import json
import os

import pytest

import subsim

UNITS = {"si": {"t": "s", "x": "m", "psi": "deg", "u": "m/s", "r": "deg/s", "rpm": "rpm"},
         "fss": {"t": "s", "x": "ft", "psi": "deg", "u": "ft/s", "r": "deg/s", "rpm": "rpm"}}


def check_sidecar(path, vehicle_file=None, command=None, units="si"):
    with open(path + ".schema.json") as f:
        j = json.load(f)
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    assert j["profile"] == "tabular-data-resource" and j["path"] == os.path.basename(path)
    fields = j["schema"]["fields"]
    assert [x["name"] for x in fields] == header
    for x in fields:
        assert x["description"] and x["description"] != "undocumented", (path, x)
        assert x["type"] in ("number", "integer", "string")
    by = {x["name"]: x for x in fields}
    assert j["units"].startswith(units)
    for name, unit in UNITS[units].items():
        if name in by:
            assert by[name]["unit"] == unit, (path, name)
    p = j["provenance"]
    assert p["subsim_version"] == subsim.__version__ == j["subsim_version"]
    if command:
        assert p["options"]["command"] == command and p["command_line"].startswith("subsim " + command)
    for e in p["inputs"]:
        with open(e["path"], "rb") as f:
            data = f.read()
        assert e["sha1"] == hashlib.sha1(data).hexdigest() and e["bytes"] == len(data)
    if vehicle_file:
        assert os.path.realpath(p["vehicle"]["path"]) == os.path.realpath(vehicle_file)
        with open(vehicle_file, "rb") as f:
            assert p["vehicle"]["sha1"] == hashlib.sha1(f.read()).hexdigest()
    return j


@pytest.fixture(scope="module")
def nps():
    return subsim.load_vehicle("nps_auv2").file


def test_simulate_and_synthesize(run_cli, tmp_path, nps):
    out = tmp_path / "tc.csv"
    run_cli("simulate", "--vehicle", "nps_auv2", "--maneuver", "turning_circle", "--set",
            "vehicle.coefficients.NDR=-0.02", "--out", out)
    j = check_sidecar(str(out), nps, "simulate")
    assert j["provenance"]["options"]["set"] == ["vehicle.coefficients.NDR=-0.02"]
    assert os.path.basename(j["provenance"]["maneuver"]["path"]) == "turning_circle.yaml"
    fields = {x["name"]: x for x in j["schema"]["fields"]}
    assert fields["psi"]["description"].startswith("heading")
    run_cli("synthesize", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", 20, "--out",
            tmp_path / "trial.csv")
    check_sidecar(str(tmp_path / "trial.csv"), nps, "synthesize")
    # the CSV on standard output has no sidecar
    run_cli("simulate", "--vehicle", "nps_auv2", "--maneuver", "turning_circle", "--duration", 5, "--out", "-")
    assert sorted(os.listdir(tmp_path)) == ["tc.csv", "tc.csv.schema.json", "trial.csv", "trial.csv.schema.json"]


def test_fit_and_predict(run_cli, tmp_path, trial, nps):
    log = trial("nps_auv2_zigzag20.csv")
    run_cli("fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + log, "--free", "NRU,NDR", "--sensors",
            "ins_dvl_depth", "--duration", 30, "--no-plots", "--out", tmp_path / "fit")
    j = check_sidecar(str(tmp_path / "fit" / "fit_zigzag20.csv"), nps, "fit")
    assert any(os.path.realpath(e["path"]) == os.path.realpath(log) for e in j["provenance"]["inputs"])
    fields = {x["name"]: x for x in j["schema"]["fields"]}
    assert fields["psi_fitted"]["unit"] == "deg" and "fitted" in fields["psi_fitted"]["description"]
    run_cli("predict", "--fit", tmp_path / "fit", "--maneuver", "zigzag10", "--samples", 20, "--duration", 40,
            "--no-plots", "--out", tmp_path / "pred")
    for name in ("bands.csv", "samples.csv"):
        j = check_sidecar(str(tmp_path / "pred" / name), None, "predict")
    fields = {x["name"]: x for x in j["schema"]["fields"]}
    assert fields["NRU"]["description"].startswith("coefficient NRU") and fields["overshoot1"]["unit"] == "deg"


def test_sensitivity_and_thesis_report(run_cli, tmp_path):
    run_cli("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--method", "local", "--params",
            "NDR,NRU", "--duration", 60, "--no-plots", "--out", tmp_path / "sens")
    j = check_sidecar(str(tmp_path / "sens" / "local_series.csv"), None, "sensitivity")
    fields = {x["name"]: x for x in j["schema"]["fields"]}
    assert fields["NDR:psi"]["unit"] == "deg" and "d psi / d ln NDR" in fields["NDR:psi"]["description"]
    run_cli("thesis-report", "--no-plots", "--out", tmp_path / "thesis")
    csvs = glob.glob(str(tmp_path / "thesis" / "*.csv"))
    assert len(csvs) >= 8
    for c in csvs:
        check_sidecar(c, None, "thesis-report", units="fss")


def test_every_csv_of_a_report_folder_has_one(run_cli, tmp_path, trial):
    # a fit on two trials: one sidecar per CSV, none for the other files
    run_cli("fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + trial("nps_auv2_zigzag20.csv"), "--trial",
            "turning_circle=" + trial("nps_auv2_turning_circle.csv"), "--free", "NRU", "--duration", 20,
            "--no-plots", "--out", tmp_path / "fit")
    names = set(os.listdir(tmp_path / "fit"))
    csvs = {n for n in names if n.endswith(".csv")}
    assert csvs == {"fit_zigzag20.csv", "fit_turning_circle.csv"}
    assert {n for n in names if n.endswith(".schema.json")} == {c + ".schema.json" for c in csvs}


def test_the_python_modules_csv_has_one(tmp_path, nps):
    v = subsim.load_vehicle("nps_auv2", {"coefficients.NDR": -0.02})
    t = subsim.simulate(v, "turning_circle", duration=10)
    t.to_csv(tmp_path / "t.csv", columns=["t", "x", "psi", "u"])
    with open(str(tmp_path / "t.csv") + ".schema.json") as f:
        j = json.load(f)
    assert [x["name"] for x in j["schema"]["fields"]] == ["t", "x", "psi", "u"]
    assert j["schema"]["fields"][2]["unit"] == "deg"
    p = j["provenance"]
    with open(nps, "rb") as f:
        assert p["vehicle"]["sha1"] == hashlib.sha1(f.read()).hexdigest()
    assert p["vehicle_overrides"] == ["vehicle.coefficients.NDR=-0.02"] and p["options"]["duration"] == 10


def test_the_python_modules_table_is_the_command_lines_writer(tmp_path, run_cli):
    """to_csv writes through the command line's writer: the same sidecar fields as `simulate
    --out`, the same values (to the CLI's 9 digits; the module's read back exactly), and a
    column name with a comma quoted as CSV quotes it."""
    t = subsim.simulate(subsim.load_vehicle("nps_auv2"), "turning_circle", duration=10)
    t.to_csv(tmp_path / "py.csv")
    run_cli("simulate", "--vehicle", "nps_auv2", "--maneuver", "turning_circle", "--duration", "10",
            "--out", tmp_path / "cli.csv")
    side = {}
    for n in ("py", "cli"):
        with open(str(tmp_path / n) + ".csv.schema.json") as f:
            side[n] = json.load(f)
    assert side["py"]["schema"] == side["cli"]["schema"] and side["py"]["units"] == side["cli"]["units"]
    assert side["py"]["provenance"]["written_by"] == "the subsim Python module"
    rows = {}
    for n in ("py", "cli"):
        with open(tmp_path / (n + ".csv"), newline="") as f:
            rows[n] = list(csv.reader(f))
    assert rows["py"][0] == rows["cli"][0] and len(rows["py"]) == len(rows["cli"])
    for a, b in zip(rows["py"][1:], rows["cli"][1:]):
        for x, y in zip(a, b):
            assert float(x) == pytest.approx(float(y), rel=1e-8, abs=1e-6)
    odd = {"t": [0.0, 1.0], 'psi, "deg"': [1.5, float("nan")]}
    subsim._core.write_table(str(tmp_path / "odd.csv"), list(odd), [[0.0, 1.5], [1.0, float("nan")]], "si", None, "{}")
    with open(tmp_path / "odd.csv", newline="") as f:
        back = list(csv.reader(f))
    assert back == [["t", 'psi, "deg"'], ["0", "1.5"], ["1", ""]]
