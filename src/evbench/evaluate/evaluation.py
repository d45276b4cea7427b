"""Evaluation of a vehicle: every registered metric provider contributes metric keys.

A provider is a function ``provider(vehicle, settings) -> dict[str, float]`` named in ``PROVIDERS`` as
``"module:function"`` (imported lazily). Issues add providers; the JSON keys they produce are stable.
A provider that fails is reported in ``Evaluation.failures`` and its keys are absent: no NaN reaches a
metric.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from importlib import import_module

from ..params.vehicle import Vehicle

# name -> "module:function"; order = order of the keys in the output
PROVIDERS: dict[str, str] = {
    "longitudinal": "evbench.maneuvers.longitudinal_metrics:longitudinal_metrics",
    "cost": "evbench.design.cost_metrics:cost_metrics",
    "powertrain": "evbench.maneuvers.powertrain_metrics:powertrain_metrics",
    "ride": "evbench.maneuvers.ride_metrics:ride_metrics",
    "reference": "evbench.design.reference_metrics:reference_metrics",
    "handling": "evbench.maneuvers.handling_metrics:handling_metrics",
}


EVALUATION_MODES = ("specified", "reference")


@dataclass(frozen=True)
class EvaluationSettings:
    """Settings of an evaluation (solver options, kept apart from the vehicle)."""

    battery_mode: str = "simple"
    providers: tuple[str, ...] | None = None  # None = all registered
    mode: str = "specified"  # "specified": the vehicle as given; "reference": its state-of-the-art reference

    def __post_init__(self) -> None:
        from ..core.errors import InputError

        if self.mode not in EVALUATION_MODES:
            raise InputError(f"unknown mode {self.mode!r}; accepted: {', '.join(EVALUATION_MODES)}", field="mode")
        if self.battery_mode not in ("simple", "ecm"):
            raise InputError(f"unknown battery mode {self.battery_mode!r}; accepted: simple, ecm", field="battery_mode")
        unknown = [p for p in (self.providers or ()) if p not in PROVIDERS]
        if unknown:
            raise InputError(f"unknown provider(s) {', '.join(unknown)}; accepted: {', '.join(PROVIDERS)}",
                             field="providers")  # fmt: skip


@dataclass
class Evaluation:
    """Metrics of one vehicle with the list of estimated inputs and the providers that failed."""

    vehicle_id: str
    metrics: dict[str, float] = field(default_factory=dict)
    estimated: list[str] = field(default_factory=list)
    failures: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def to_json(self) -> dict:
        """The JSON form used by ``evbench evaluate --json``."""
        out = {"id": self.vehicle_id, "metrics": self.metrics, "estimated": self.estimated}
        if self.failures:
            out["failures"] = self.failures
        return out


def _resolve(spec: str):
    module, func = spec.split(":")
    return getattr(import_module(module), func)


def evaluate_vehicle(vehicle: Vehicle, settings: EvaluationSettings | None = None) -> Evaluation:
    """Alias of :func:`evaluate` (exposed as ``evbench.evaluate_vehicle``)."""
    return evaluate(vehicle, settings)


def evaluate(vehicle: Vehicle, settings: EvaluationSettings | None = None) -> Evaluation:
    """Run every registered provider (or ``settings.providers``) on ``vehicle``."""
    from ..core.errors import EvbenchError

    settings = settings or EvaluationSettings()
    names: Iterable[str] = settings.providers or PROVIDERS.keys()
    notes = []
    if settings.mode == "reference":
        from ..design.reference import reference_vehicle  # the seed-004 reference model (packaging issue)

        vehicle = reference_vehicle(vehicle)[0]
        notes.append("evaluated on the state-of-the-art reference model of the vehicle")
    ev = Evaluation(vehicle.id, estimated=sorted(vehicle.estimated), notes=notes)
    for name in names:
        try:
            values = _resolve(PROVIDERS[name])(vehicle, settings)
        except EvbenchError as exc:
            ev.failures[name] = str(exc)
            continue
        for key, value in values.items():
            if value is None or (isinstance(value, float) and not math.isfinite(value)):
                ev.failures[f"{name}.{key}"] = "no finite value"
                continue
            ev.metrics[key] = float(value)
    return ev
