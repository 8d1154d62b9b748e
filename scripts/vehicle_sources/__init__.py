# SPDX-License-Identifier: BSD-3-Clause
"""The vehicles scripts/make_vehicles.py builds, one module per source (docs/vehicles.md)."""
