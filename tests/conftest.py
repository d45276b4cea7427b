"""Shared fixtures: built-in vehicles and small helpers."""

from __future__ import annotations

import os

import matplotlib
import pytest

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def fleet():
    """The built-in vehicles."""
    import evbench

    return evbench.builtin_vehicles()


@pytest.fixture(scope="session")
def m3(fleet):
    """Tesla Model 3 SR+ (RWD)."""
    return fleet["tesla_m3_srp_2021"]


@pytest.fixture(scope="session")
def awd(fleet):
    """Jaguar I-Pace (AWD, two equal PMSM)."""
    return fleet["jaguar_ipace_ev400_2018"]
