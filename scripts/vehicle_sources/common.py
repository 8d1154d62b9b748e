# SPDX-License-Identifier: BSD-3-Clause
"""What the vehicle builders share: where the files go and how a number is written."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "datasets", "vehicles")


def fmt(x):
    return f"{x:.10g}"
