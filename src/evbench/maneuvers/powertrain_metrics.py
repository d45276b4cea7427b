"""Evaluate provider of the electric powertrain (issue 3): charging 10-80 %, machine and drivetrain efficiency."""

from __future__ import annotations

import math

from ..components.inverter import check_battery_voltage
from ..components.machine import machine_map_for
from ..core.errors import SimulationError
from ..models.longitudinal import LongitudinalSettings
from ..params.vehicle import Vehicle
from .charging import charge_ecm, charge_seed
from .drive import drive

WLTP_CYCLE = "wltc_class3b"


def powertrain_metrics(vehicle: Vehicle, settings=None) -> dict[str, float]:
    """Metric keys ``charge_10_80_min`` (seed 004 eq. 2), ``charge_10_80_min_ecm`` (pack-ECM CC-CV),
    ``motor_peak_efficiency`` (highest machine efficiency of the drive units, motoring, 0..1) and
    ``wltp_mean_drivetrain_efficiency`` (WLTC wheel traction energy / DC energy drawn for driving, 0..1).
    """
    check_battery_voltage(vehicle.battery, vehicle.id)
    out: dict[str, float] = {"charge_10_80_min": charge_seed(vehicle).minutes}
    ecm = charge_ecm(vehicle)
    if ecm.status != "ok":
        raise SimulationError(f"{vehicle.id}: ECM charge failed: {ecm.message}")
    out["charge_10_80_min_ecm"] = ecm.minutes
    out["motor_peak_efficiency"] = max(machine_map_for(du).peak_efficiency() for du in vehicle.drive_units)
    mode = getattr(settings, "battery_mode", "simple")
    wltp = drive(vehicle, WLTP_CYCLE, LongitudinalSettings(battery_mode=mode, record=False))
    eta = wltp.mean_drivetrain_efficiency
    if not math.isfinite(eta):
        raise SimulationError(f"{vehicle.id}: no traction energy on {WLTP_CYCLE}")
    out["wltp_mean_drivetrain_efficiency"] = eta
    return out
