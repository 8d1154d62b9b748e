# SPDX-License-Identifier: BSD-3-Clause
"""Bad input is a Python exception with the command line's message; a diverged run is a
DivergenceError; a refused change leaves the vehicle as it was."""
import pytest

import subsim


def test_an_unknown_vehicle_names_the_nearest(tmp_path):
    with pytest.raises(ValueError, match=r"nps_auv3.*nearest shipped: nps_auv2"):
        subsim.load_vehicle("nps_auv3")


def test_a_bad_value_names_file_line_and_key(tmp_path):
    src = open(subsim.load_vehicle("nps_auv2").file).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(src.replace("length: 5.3", "length: -5.3", 1))
    assert bad.read_text() != src
    with pytest.raises(ValueError) as e:
        subsim.load_vehicle(bad)
    assert str(bad) in str(e.value) and "length" in str(e.value)
    line = [i + 1 for i, l in enumerate(bad.read_text().splitlines()) if "length: -5.3" in l][0]
    assert ":%d:" % line in str(e.value)


def test_a_refused_change_leaves_the_vehicle_as_it_was():
    v = subsim.load_vehicle("nps_auv2")
    with pytest.raises(ValueError, match="length: expected a positive number"):
        v.set("length", -1)
    assert v.length == 5.3 and v.overrides == []
    with pytest.raises(KeyError, match="unknown coefficient"):
        v.coefficients["NOPE"] = 1
    with pytest.raises(KeyError):
        v.coefficients["NOPE"]


def test_bad_keywords_are_value_errors():
    v = subsim.load_vehicle("nps_auv2")
    for kw in ({"model": "linear"}, {"integrator": "euler"}, {"dt": -1}, {"mode": "fast"}):
        with pytest.raises(ValueError):
            subsim.simulate(v, "turning_circle", **kw)
    with pytest.raises(ValueError, match="method"):
        subsim.sensitivity(v, "turning_circle", method="fast99")


def test_a_diverging_run_is_a_divergence_error():
    v = subsim.load_vehicle("nps_auv2")
    v.coefficients["NRU"] = 5.0  # yaw damping of the wrong sign, 400 times too large
    with pytest.raises(subsim.DivergenceError, match="diverged") as e:
        subsim.simulate(v, "zigzag20")
    assert isinstance(e.value, RuntimeError) and 0 < e.value.time < 5


def test_a_misspelt_coefficient_suggests_the_nearest_name():
    v = subsim.load_vehicle("nps_auv2")
    with pytest.raises(KeyError, match="did you mean `NDR`"):
        v.coefficients["ndr"]
    with pytest.raises(ValueError, match="did you mean `YRU`"):
        subsim.fit(v, {"zigzag20": subsim.datasets_dir() + "/trials/nps_auv2_zigzag20.csv"}, free=["YRUU"])
