# SPDX-License-Identifier: BSD-3-Clause
"""sensitivity() against `subsim sensitivity`, and the same numbers for any thread count."""
import numpy as np
import pytest

import subsim


def test_sobol_is_the_clis(cli_report):
    v = subsim.load_vehicle("nps_auv2")
    s = subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU", "YVU"], samples=64,
                           replicates=4, duration=60)
    ref = cli_report("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "turning_circle", "--method", "sobol",
                     "--params", "NDR,NRU,YVU", "--samples", 64, "--replicates", 4, "--duration", 60)
    assert s.params == ["NDR", "NRU", "YVU"] and s.S1.shape == (len(s.metrics), 3)
    assert s.report == ref
    assert np.all(s.S1_lo <= s.S1 + 1e-12) and np.all(s.S1 <= s.S1_hi + 1e-12)
    # the indices in the report, metric by metric
    for k, metric in enumerate(ref["metrics"]):
        assert metric["name"] == s.metrics[k]


@pytest.mark.parametrize("method", ["oat", "local", "morris"])
def test_the_other_methods_are_the_clis(cli_report, method):
    v = subsim.load_vehicle("nps_auv2")
    s = subsim.sensitivity(v, "zigzag20", method=method, params=["NDR", "NRU"], trajectories=4, duration=60)
    ref = cli_report("sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--method", method,
                     "--params", "NDR,NRU", "--trajectories", 4, "--duration", 60)
    assert s.report == ref
    key = {"oat": "plus", "local": "d_dlnc", "morris": "mu_star"}[method]
    assert getattr(s, key).shape == (len(s.metrics), 2) and np.all(np.isfinite(getattr(s, key)))


def test_sobol_is_the_same_on_one_thread_and_two():
    v = subsim.load_vehicle("nps_auv2")
    a = subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU"], samples=32, duration=60,
                           threads=1)
    b = subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU"], samples=32, duration=60,
                           threads=2)
    np.testing.assert_array_equal(a.S1, b.S1)
    np.testing.assert_array_equal(a.ST, b.ST)
