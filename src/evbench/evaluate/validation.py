"""Validation of simulated metrics against the real vehicles' ``real_*`` values of the spec sheet."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.stats import deviation_pct
from .evaluation import Evaluation

# metric key -> (RealValues field, label)
VALIDATION_PAIRS: dict[str, tuple[str, str]] = {
    "accel_0_100_s": ("accel_0_100_s", "0-100 km/h [s]"),
    "consumption_wltp_grid_kwh_100km": ("wltp_consumption_kwh_100km", "WLTP consumption incl. charging [kWh/100km]"),
    "range_wltp_km": ("wltp_range_km", "WLTP range [km]"),
    "consumption_ecotest_grid_kwh_100km": ("ecotest_consumption_kwh_100km", "Ecotest consumption [kWh/100km]"),
    "charge_10_80_min": ("dc_charge_10_80_min", "DC charge 10-80 % [min] (Rosenberger et al. method)"),
    "charge_10_80_min_ecm": ("dc_charge_10_80_min", "DC charge 10-80 % [min] (ECM CC-CV)"),
    "trunk_volume_l": ("trunk_volume_l", "trunk volume [l]"),
    "slalom_18m_kmh": ("slalom_18m_kmh", "18 m slalom [km/h]"),
}


@dataclass
class ValidationRow:
    """Deviation statistics of one metric over the vehicles that have a real value (deviations in %)."""

    metric: str
    label: str
    n: int
    mean_pct: float
    mean_abs_pct: float
    max_abs_pct: float
    worst_vehicle: str
    per_vehicle_pct: dict[str, float]


def validate(evaluations: list[Evaluation], vehicles: dict) -> list[ValidationRow]:
    """Deviation (sim - real) / real in % per metric: mean, mean absolute, max absolute."""
    rows = []
    for key, (real_field, label) in VALIDATION_PAIRS.items():
        dev: dict[str, float] = {}
        for ev in evaluations:
            real = getattr(vehicles[ev.vehicle_id].real, real_field)
            sim = ev.metrics.get(key)
            if real and sim is not None:
                dev[ev.vehicle_id] = deviation_pct(sim, real)
        if not dev:
            continue
        vals = np.array(list(dev.values()))
        worst = max(dev, key=lambda k: abs(dev[k]))
        rows.append(
            ValidationRow(
                key,
                label,
                len(vals),
                float(vals.mean()),
                float(np.abs(vals).mean()),
                float(np.abs(vals).max()),
                worst,
                dev,
            )
        )
    return rows
