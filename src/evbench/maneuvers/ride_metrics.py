"""Evaluate provider of the ride metrics (``evbench evaluate --json``).

Keys: ``ride_weighted_accel_rms_mps2`` (ISO 2631-1 Wk, driver seat, ISO 8608 class C at 80 km/h, fixed seed,
passive suspension, 30 s), ``ride_dynamic_tire_load_ratio`` (largest corner r.m.s. dynamic tyre load /
static load on the same run), ``body_bounce_hz`` and ``wheel_hop_hz`` (undamped modes of the linear 7-DOF
model, see :func:`evbench.models.ride.body_bounce_and_wheel_hop_hz`).
"""

from __future__ import annotations

from ..core.errors import SimulationError
from ..core.units import KMH_PER_MPS
from ..models.ride import body_bounce_and_wheel_hop_hz
from .ride import RideScenario, full_car_from_vehicle, ride

EVALUATION_SCENARIO = RideScenario(road="iso8608:C", speed_mps=80.0 / KMH_PER_MPS, duration_s=30.0, seed=2631)


def ride_metrics(vehicle, settings=None) -> dict[str, float]:
    """Ride metrics of ``vehicle`` on the standard evaluation scenario (SI; frequencies in Hz)."""
    params = full_car_from_vehicle(vehicle)
    res = ride(params, EVALUATION_SCENARIO)
    if not res.ok:
        raise SimulationError(f"ride: {res.message}")
    bounce_hz, hop_hz = body_bounce_and_wheel_hop_hz(params)
    m = res.metrics
    return {
        "ride_weighted_accel_rms_mps2": m["ride_weighted_accel_rms_mps2"],
        "ride_dynamic_tire_load_ratio": m["dynamic_tire_load_ratio"],
        "body_bounce_hz": bounce_hz,
        "wheel_hop_hz": hop_hz,
    }
