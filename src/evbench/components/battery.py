"""Battery cell equivalent circuit (R0 + two RC pairs, seed 001 Fig. 1) and the series x parallel pack.

PLACEHOLDER parameters (to be replaced by the powertrain issue with shipped OCV curves per chemistry
and SOC-dependent resistances). The contract used by the longitudinal kernel is
:class:`PackEcm` and the numba function :func:`pack_power_step`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from ..params.vehicle import Battery


class PackEcm(NamedTuple):
    """Cell ECM parameters (per cell) and the pack configuration, as numba-friendly arrays/scalars."""

    soc_grid: np.ndarray  # uniform 0..1
    ocv_cell_v: np.ndarray  # open-circuit voltage over soc_grid, V
    r0_cell_ohm: np.ndarray  # ohmic resistance over soc_grid, ohm
    r1_cell_ohm: float
    tau1_s: float
    r2_cell_ohm: float
    tau2_s: float
    cells_series: int
    cells_parallel: int
    capacity_cell_c: float  # coulomb (A s)
    v_cell_min: float
    v_cell_max: float
    i_cell_max_discharge_a: float
    i_cell_max_charge_a: float


def _placeholder_ocv(chemistry: str, soc: np.ndarray) -> np.ndarray:
    if chemistry == "LFP":
        return 3.0 + 0.25 * soc + 0.08 * np.tanh((soc - 0.05) * 20) + 0.1 * np.maximum(soc - 0.95, 0) * 20
    return 3.3 + 0.85 * soc - 0.1 * np.exp(-soc * 15) + 0.05 * np.maximum(soc - 0.9, 0) * 10


def pack_ecm(battery: Battery) -> PackEcm:
    """ECM of ``battery`` (placeholder values: R0 such that the pack loses ~2 % at 1C)."""
    soc = np.linspace(0.0, 1.0, 21)
    ocv = _placeholder_ocv(battery.chemistry.value, soc)
    q_ah = battery.cell_capacity_ah
    v_nom = battery.nominal_voltage_v / battery.cells_series
    r0 = 0.012 * v_nom / q_ah * np.ones_like(soc) * (1.0 + 0.5 * np.exp(-soc * 8.0))
    return PackEcm(
        soc_grid=soc, ocv_cell_v=ocv, r0_cell_ohm=r0,
        r1_cell_ohm=0.006 * v_nom / q_ah, tau1_s=20.0, r2_cell_ohm=0.004 * v_nom / q_ah, tau2_s=400.0,
        cells_series=battery.cells_series, cells_parallel=battery.cells_parallel,
        capacity_cell_c=q_ah * 3600.0, v_cell_min=2.5 if battery.chemistry.value == "LFP" else 3.0,
        v_cell_max=3.65 if battery.chemistry.value == "LFP" else 4.2,
        i_cell_max_discharge_a=5.0 * q_ah, i_cell_max_charge_a=3.0 * q_ah,
    )  # fmt: skip


@njit(cache=True)
def _interp_soc(soc_grid, values, soc):
    n = soc_grid.shape[0]
    f = (soc - soc_grid[0]) / (soc_grid[1] - soc_grid[0])
    if f <= 0.0:
        return values[0]
    if f >= n - 1:
        return values[n - 1]
    i = int(f)
    u = f - i
    return values[i] * (1.0 - u) + values[i + 1] * u


@njit(cache=True)
def pack_power_step(
    power_w, soc, v1, v2, dt_s, soc_grid, ocv_cell_v, r0_cell_ohm, r1, tau1, r2, tau2, n_s, n_p, q_c
):
    """Advance the pack ECM by dt under terminal power ``power_w`` (+ discharge).

    Returns (pack current A, terminal voltage V, new soc, new v1, new v2, loss W, delivered power W).
    The cell current solves p = i (E - i R0) with E = OCV - v1 - v2; if p exceeds E^2/(4 R0), the
    deliverable maximum is taken (the caller sees delivered < requested).
    """
    ocv = _interp_soc(soc_grid, ocv_cell_v, soc)
    r0 = _interp_soc(soc_grid, r0_cell_ohm, soc)
    e = ocv - v1 - v2
    p_cell = power_w / (n_s * n_p)
    disc = e * e - 4.0 * r0 * p_cell
    if disc < 0.0:
        disc = 0.0
        p_cell = e * e / (4.0 * r0)
    i_cell = (e - math.sqrt(disc)) / (2.0 * r0)
    v_t = e - i_cell * r0
    a1 = math.exp(-dt_s / tau1)
    a2 = math.exp(-dt_s / tau2)
    v1_new = v1 * a1 + r1 * (1.0 - a1) * i_cell
    v2_new = v2 * a2 + r2 * (1.0 - a2) * i_cell
    loss_cell = i_cell * i_cell * r0 + v1 * v1 / r1 + v2 * v2 / r2
    soc_new = soc - i_cell * dt_s / q_c
    return (i_cell * n_p, v_t * n_s, soc_new, v1_new, v2_new, loss_cell * n_s * n_p, p_cell * n_s * n_p)
