"""Evaluate provider of the longitudinal slice (seed 004 §4.1): 0-100, top speed, WLTP, Ecotest range."""

from __future__ import annotations

import math

from ..core.errors import SimulationError
from ..models.longitudinal import LongitudinalSettings
from ..params.vehicle import Vehicle
from .drive import accel_batch, drive

WLTP_CYCLE = "wltc_class3b"
ECOTEST_CYCLE = "ecotest"


def longitudinal_metrics(vehicle: Vehicle, settings=None) -> dict[str, float]:
    """Metric keys ``accel_0_100_s``, ``top_speed_kmh``, ``consumption_wltp_battery_kwh_100km``,
    ``consumption_wltp_grid_kwh_100km``, ``range_wltp_km``, ``range_ecotest_km`` (+ Ecotest consumption
    and trace flags)."""
    mode = getattr(settings, "battery_mode", "simple")
    ls = LongitudinalSettings(battery_mode=mode, record=False)
    acc = accel_batch([vehicle], ls)
    t100 = float(acc["accel_0_100_s"][0])
    if not math.isfinite(t100):
        raise SimulationError(f"{vehicle.id}: 100 km/h not reached within 60 s")
    wltp = drive(vehicle, WLTP_CYCLE, ls)
    eco = drive(vehicle, ECOTEST_CYCLE, ls)
    return {
        "accel_0_100_s": t100,
        "top_speed_kmh": float(acc["top_speed_kmh"][0]),
        "consumption_wltp_battery_kwh_100km": wltp.consumption_battery_kwh_100km,
        "consumption_wltp_grid_kwh_100km": wltp.consumption_grid_kwh_100km,
        "range_wltp_km": wltp.range_km,
        "range_ecotest_km": eco.range_km,
        "consumption_ecotest_grid_kwh_100km": eco.consumption_grid_kwh_100km,
        "wltp_max_speed_shortfall_kmh": wltp.max_speed_shortfall_kmh,
    }
