"""Provider ``ride``: ISO 2631 weighted seat acceleration, dynamic tyre load, body and wheel modes.

Keys: ``ride_weighted_accel_rms_mps2`` (ISO 2631-1 Wk, driver seat, ISO 8608 class C at 80 km/h, fixed
seed, passive suspension, 30 s), ``ride_dynamic_tire_load_ratio`` (largest corner r.m.s. dynamic tyre
load / static load on the same run), ``body_bounce_hz`` and ``wheel_hop_hz`` (undamped modes of the
linear 7-DOF model, see :func:`evbench.models.full_car_linear.body_bounce_and_wheel_hop_hz`).
"""

from __future__ import annotations

from ...core.errors import SimulationError
from ...core.units import KMH_PER_MPS
from ...maneuvers.ride import EVALUATION_METRICS, RideScenario, evaluation_key, ride
from ...models.full_car import FullCarParams
from ...models.full_car_linear import body_bounce_and_wheel_hop_hz
from ...params.vehicle import Vehicle
from ..context import EvaluationContext
from .base import ProviderSpec, metric_keys

EVALUATION_SCENARIO = RideScenario(road="iso8608:C", speed_mps=80.0 / KMH_PER_MPS, duration_s=30.0, seed=2631)


def ride_metrics(
    vehicle: Vehicle, settings: object = None, *, context: EvaluationContext | None = None
) -> dict[str, float]:
    """Ride metrics of ``vehicle`` on :data:`EVALUATION_SCENARIO` (SI; frequencies in Hz)."""
    params = FullCarParams.from_vehicle(vehicle)
    res = ride(params, EVALUATION_SCENARIO)
    if not res.ok:
        raise SimulationError(f"ride: {res.message}")
    bounce_hz, hop_hz = body_bounce_and_wheel_hop_hz(params)
    m = res.metrics
    out = {evaluation_key(k): m[k] for k in EVALUATION_METRICS}  # one namespace rule: ``ride_`` once
    return {**out, "body_bounce_hz": bounce_hz, "wheel_hop_hz": hop_hz}


SPEC = ProviderSpec(
    "ride",
    metric_keys(
        ("ride_weighted_accel_rms_mps2", "m/s²", "ISO 2631-1 Wk r.m.s. seat acceleration, ISO 8608 C, 80 km/h"),
        ("ride_dynamic_tire_load_ratio", "1", "largest corner r.m.s. dynamic tyre load / static load"),
        ("body_bounce_hz", "Hz", "undamped body bounce mode of the linear 7-DOF model"),
        ("wheel_hop_hz", "Hz", "undamped wheel hop mode of the linear 7-DOF model"),
    ),
    ride_metrics,
)
