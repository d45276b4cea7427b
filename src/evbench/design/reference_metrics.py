"""Evaluate provider of the reference model: ``evbench evaluate --json`` keys of issue 6."""

from __future__ import annotations

from ..params.vehicle import Vehicle
from .reference import METRIC_KEYS, reference_vehicle


def reference_metrics(vehicle: Vehicle, settings: object = None) -> dict[str, float]:
    """``reference_mass_kg`` (kg), ``reference_battery_net_kwh`` (kWh), ``h61_1_mm``, ``h61_2_mm``,
    ``l50_2_mm`` (mm) and ``trunk_volume_l`` (litres) of the state-of-the-art reference of ``vehicle``.

    Raises :class:`~evbench.core.errors.InputError` (reported as a provider failure) when the package does not close.
    """
    _, report = reference_vehicle(vehicle)
    m = report.metrics
    return {k: float(m[k]) for k in METRIC_KEYS}
