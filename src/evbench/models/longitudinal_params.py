"""Vehicles -> the numba-friendly arrays of the longitudinal kernels (leading variant axis).

Machine maps are de-duplicated: variants that share a drive unit share one loss table.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import NamedTuple

import numpy as np

from ..components.battery import pack_ecm
from ..components.machine import machine_map_for
from ..components.machine.maps import STANDARD_SPEED_POINTS, STANDARD_TORQUE_POINTS, MachineMap
from ..params.vehicle import Axle, DriveLayout, DriveUnit, Vehicle


class LongitudinalArrays(NamedTuple):
    """Per-variant parameters (shape (n,) or (n, 2) for [front, rear]) and the shared map tables."""

    mass: np.ndarray
    m_eff: np.ndarray
    cda: np.ndarray
    crr: np.ndarray
    front_frac: np.ndarray
    cg_h: np.ndarray
    wheelbase: np.ndarray
    has_axle: np.ndarray
    gear: np.ndarray
    eta_gb: np.ndarray
    r: np.ndarray
    eta_inv: np.ndarray
    w_max: np.ndarray
    w_dx: np.ndarray
    t_y0: np.ndarray
    t_dy: np.ndarray
    mi: np.ndarray
    loss_tabs: np.ndarray
    tmax_tabs: np.ndarray
    p_aux: np.ndarray
    eta_batt: np.ndarray
    regen_decel: np.ndarray
    regen_p_max: np.ndarray
    regen_fade: np.ndarray
    e_gross: np.ndarray
    e_net: np.ndarray
    v_max_limit: np.ndarray
    v_nom: np.ndarray
    ecm_soc: np.ndarray
    ecm_ocv: np.ndarray
    ecm_r0: np.ndarray
    ecm_scal: np.ndarray
    maps: tuple


_MAP_CACHE: OrderedDict = OrderedDict()
_MAP_CACHE_SIZE = 512


def _map_key(du: DriveUnit) -> tuple:
    return (du.motor_type.value, du.layout.value, du.peak_torque_nm, du.peak_power_w, du.max_speed_radps)


def drive_unit_map(du: DriveUnit) -> MachineMap:
    """The standard-grid map of a drive unit (cached by its machine parameters)."""
    key = _map_key(du)
    m = _MAP_CACHE.get(key)
    if m is None:
        m = machine_map_for(du)
        if m.loss_w.shape != (STANDARD_SPEED_POINTS, STANDARD_TORQUE_POINTS):
            m = m.resample()
        _MAP_CACHE[key] = m
        if len(_MAP_CACHE) > _MAP_CACHE_SIZE:
            _MAP_CACHE.popitem(last=False)
    return m


def equivalent_mass_kg(v: Vehicle) -> float:
    """Translational mass plus rotating masses (4 wheels, rotors through the gear ratio), kg."""
    r = 0.5 * (v.tires.front.dynamic_radius_m + v.tires.rear.dynamic_radius_m)
    j = 4.0 * v.mass.wheel_inertia_kgm2
    for du in v.drive_units:
        j += du.rotor_inertia_kgm2 * du.gear_ratio**2
    return v.mass.test_mass_kg + j / r**2


def pack_vehicles(vehicles: list[Vehicle], with_ecm: bool = False) -> LongitudinalArrays:
    """Arrays for ``vehicles`` (ECM arrays filled only when ``with_ecm``)."""
    n = len(vehicles)
    f = lambda: np.zeros(n)  # noqa: E731
    f2 = lambda: np.zeros((n, 2))  # noqa: E731
    mass, m_eff, cda, crr, ff, cgh, wb = f(), f(), f(), f(), f(), f(), f()
    p_aux, eta_b, rd, rp, rf, eg, en, vlim, vnom = f(), f(), f(), f(), f(), f(), f(), f(), f()
    has = np.zeros((n, 2), dtype=np.bool_)
    gear, eta_gb, r, eta_inv, w_max, w_dx, t_y0, t_dy = (f2() for _ in range(8))
    gear[:] = 1.0
    eta_gb[:] = 1.0
    eta_inv[:] = 1.0
    w_max[:] = 1.0
    w_dx[:] = 1.0
    t_dy[:] = 1.0
    mi = np.zeros((n, 2), dtype=np.int64)
    maps: list[MachineMap] = []
    index: dict[tuple, int] = {}
    ecm_soc = ecm_ocv = ecm_r0 = None
    ecm_scal = np.ones((n, 7))
    ecm_rows = []
    for i, v in enumerate(vehicles):
        mass[i] = v.mass.test_mass_kg
        m_eff[i] = equivalent_mass_kg(v)
        cda[i] = v.aero.cda_m2
        crr[i] = v.tires.rolling_resistance_coefficient
        ff[i] = v.mass.front_axle_load_frac
        cgh[i] = v.mass.cg_height_m
        wb[i] = v.dimensions.wheelbase_m
        r[i, 0] = v.tires.front.dynamic_radius_m
        r[i, 1] = v.tires.rear.dynamic_radius_m
        for du in v.drive_units:
            ax = 0 if du.axle == Axle.FRONT else 1
            has[i, ax] = True
            gear[i, ax] = du.gear_ratio
            eta_gb[i, ax] = du.gearbox_efficiency if du.layout == DriveLayout.CENTRAL else 1.0
            eta_inv[i, ax] = du.inverter_efficiency
            w_max[i, ax] = du.max_speed_radps
            key = _map_key(du)
            if key not in index:
                index[key] = len(maps)
                maps.append(drive_unit_map(du))
            m = maps[index[key]]
            mi[i, ax] = index[key]
            w_dx[i, ax] = m.speed_radps[1] - m.speed_radps[0]
            t_y0[i, ax] = m.torque_nm[0]
            t_dy[i, ax] = m.torque_nm[1] - m.torque_nm[0]
        p_aux[i] = v.auxiliaries.power_w
        eta_b[i] = v.battery.efficiency
        rd[i] = v.brakes.regen_max_decel_mps2
        rp[i] = v.brakes.regen_max_power_w
        rf[i] = v.brakes.regen_fade_speed_mps
        eg[i] = v.battery.gross_energy_j
        en[i] = v.battery.net_energy_j
        vlim[i] = v.max_speed_mps
        vnom[i] = v.battery.nominal_voltage_v
        if with_ecm:
            e = pack_ecm(v.battery)
            ecm_rows.append(e)
            ecm_scal[i] = (e.r1_cell_ohm, e.tau1_s, e.r2_cell_ohm, e.tau2_s, e.cells_series, e.cells_parallel,
                           e.capacity_cell_c)  # fmt: skip
    if with_ecm:
        k = max(len(e.soc_grid) for e in ecm_rows)
        ecm_soc, ecm_ocv, ecm_r0 = np.zeros((n, k)), np.zeros((n, k)), np.zeros((n, k))
        for i, e in enumerate(ecm_rows):
            grid = np.linspace(0.0, 1.0, k)
            ecm_soc[i] = grid
            ecm_ocv[i] = np.interp(grid, e.soc_grid, e.ocv_cell_v)
            ecm_r0[i] = np.interp(grid, e.soc_grid, e.r0_cell_ohm)
            vnom[i] = float(np.interp(0.5, e.soc_grid, e.ocv_cell_v)) * e.cells_series
    else:
        ecm_soc = np.tile(np.linspace(0.0, 1.0, 2), (n, 1))
        ecm_ocv = np.ones((n, 2))
        ecm_r0 = np.ones((n, 2))
    loss_tabs = np.stack([m.loss_w for m in maps])
    tmax_tabs = np.stack([m.max_torque_nm for m in maps])
    return LongitudinalArrays(
        mass, m_eff, cda, crr, ff, cgh, wb, has, gear, eta_gb, r, eta_inv, w_max, w_dx, t_y0, t_dy, mi,
        loss_tabs, tmax_tabs, p_aux, eta_b, rd, rp, rf, eg, en, vlim, vnom, ecm_soc, ecm_ocv, ecm_r0, ecm_scal,
        tuple(maps),
    )  # fmt: skip
