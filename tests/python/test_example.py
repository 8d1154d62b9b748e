# SPDX-License-Identifier: BSD-3-Clause
"""docs/examples/notebook.py runs, recovers the twin within 3 σ and draws its figure."""
import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "docs", "examples", "notebook.py")


def test_the_notebook_example(tmp_path):
    pytest.importorskip("matplotlib")
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    p = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    devs = [float(x) for x in re.findall(r"\(([-+][0-9.]+) σ\)", p.stdout)]
    assert len(devs) == 3 and all(abs(d) < 3 for d in devs), p.stdout
    m = re.search(r"truth ([0-9.]+) m, start ([0-9.]+) m, fitted ([0-9.]+) m", p.stdout)
    truth, start, fitted = map(float, m.groups())
    assert abs(fitted - truth) < 0.1 * abs(start - truth)  # the fit predicts the unseen turn
    png = tmp_path / "notebook.png"
    assert png.stat().st_size > 20000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
