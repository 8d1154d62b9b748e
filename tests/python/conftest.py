# SPDX-License-Identifier: BSD-3-Clause
"""Fixtures of the Python module's tests: the subsim executable the numbers are compared with
(SUBSIM_EXE, set by ctest), and a helper that runs it."""
import csv
import io
import json
import os
import subprocess

import numpy as np
import pytest

import subsim


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("SUBSIM_EXE")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("SUBSIM_EXE must name the subsim executable (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def run_cli(exe):
    def run(*args, check=True):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError("subsim %s failed (%d): %s" % (" ".join(map(str, args)), p.returncode, p.stderr))
        return p
    return run


@pytest.fixture(scope="session")
def cli_csv(run_cli):
    """The CLI's trajectory CSV (simulate --out -) as {column: array}."""
    def read(*args):
        text = run_cli("simulate", *args, "--out", "-").stdout
        rows = list(csv.reader(io.StringIO(text)))
        head, body = rows[0], rows[1:]
        return {h: np.array([float(r[k]) for r in body]) for k, h in enumerate(head)}
    return read


@pytest.fixture(scope="session")
def cli_report(run_cli, tmp_path_factory):
    """report.json of a CLI command that writes a report folder."""
    def report(command, *args):
        out = tmp_path_factory.mktemp(command)
        run_cli(command, *args, "--no-plots", "--out", out / "r")
        with open(out / "r" / "report.json") as f:
            return json.load(f)
    return report


@pytest.fixture(scope="session")
def trial(request):
    return lambda name: os.path.join(subsim.datasets_dir(), "trials", name)
