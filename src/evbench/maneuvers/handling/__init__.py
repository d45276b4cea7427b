"""Handling manoeuvres as data (frozen dataclasses) with runners returning :class:`HandlingResult`.

``MANEUVERS`` maps the CLI names to the classes; ``maneuver_from_dict({"maneuver": "slalom", ...})``
builds one from YAML/JSON data. Every runner accepts a ``Vehicle`` or a prepared :class:`HandlingSetup`.
"""

from __future__ import annotations

from dataclasses import fields

from ...core.errors import InputError
from .course import AcceleratingCornering, DoubleLaneChange, Slalom
from .fishhook import Fishhook
from .parameters import MAX_COURSE_M, NAMED_RANGES, PARAMETER_RANGES, check_order, check_parameter  # noqa: F401
from .result import FrequencyResponseResult, HandlingResult, SteadyStateResult
from .setup import HandlingSetup, as_setup, setup_for
from .steady_state import ConstantRadius, RampSteer
from .transient import RandomSteer, SineSweep, StepSteer

MANEUVERS = {
    "ramp-steer": RampSteer,
    "constant-radius": ConstantRadius,
    "step-steer": StepSteer,
    "sine-sweep": SineSweep,
    "random-steer": RandomSteer,
    "lane-change": DoubleLaneChange,
    "fishhook": Fishhook,
    "accel-cornering": AcceleratingCornering,
    "slalom": Slalom,
}
DESCRIPTIONS = {
    "ramp-steer": "ISO 4138 steady-state circular, constant speed + slow steering ramp: gradients, max a_y (method=discrete: held angles, no ramp transient)",
    "constant-radius": "ISO 4138 steady-state circular on a fixed radius, slowly increasing speed",
    "step-steer": "ISO 7401 step steer: response times, overshoot",
    "sine-sweep": "ISO 7401 sine sweep: yaw-rate / a_y frequency response (Bode)",
    "random-steer": "ISO 7401 random steer: frequency response",
    "lane-change": "ISO 3888-2 double lane change: pass/fail (--search: max passing speed)",
    "fishhook": "NHTSA fishhook with roll-rate feedback: peak roll, two-wheel lift",
    "accel-cornering": "constant-radius cornering while accelerating (in-wheel motor study): slips, steering",
    "slalom": "18 m slalom, 10 cones: pass/fail (--search: max passing mean speed as the speed rises)",
}


def maneuver_from_dict(data: dict):
    """Manoeuvre object from ``{"maneuver": name, **parameters}`` (unknown keys are rejected)."""
    data = dict(data)
    name = data.pop("maneuver", None)
    if name not in MANEUVERS:
        raise InputError(f"unknown maneuver {name!r}; accepted: {', '.join(MANEUVERS)}", field="maneuver")
    cls = MANEUVERS[name]
    known = {f.name for f in fields(cls)}
    for k in data:
        if k not in known:
            raise InputError(f"unknown parameter {k!r} of {name}; accepted: {', '.join(sorted(known))}", field=k)
    for f in fields(cls):
        if f.name in data:
            check_parameter(name, f.name, data[f.name], f.default, str(f.type))
    check_order(name, {**{f.name: f.default for f in fields(cls)}, **data})
    return cls(**data)


def load_maneuver(path) -> object:
    """Manoeuvre from a YAML/JSON file with ``maneuver: NAME`` and its parameters."""
    return read_maneuver(path)[0]


def read_maneuver(path) -> tuple[object, frozenset[str]]:
    """(manoeuvre, the parameter names the file gives) from a YAML/JSON file with ``maneuver: NAME`` and its
    parameters: a parameter the file gives is the user's, even when it equals the default."""
    from ...core.yaml_io import read_yaml

    p = str(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise InputError("expected a mapping with 'maneuver: NAME' and parameters", source=str(p))
    try:
        return maneuver_from_dict(data), frozenset(k for k in data if k != "maneuver")
    except InputError as exc:
        raise InputError(str(exc), source=str(p)) from None
    except TypeError as exc:
        raise InputError(f"bad parameter value: {exc}", source=str(p)) from None


__all__ = [
    "DESCRIPTIONS",
    "MANEUVERS",
    "AcceleratingCornering",
    "ConstantRadius",
    "DoubleLaneChange",
    "Fishhook",
    "FrequencyResponseResult",
    "HandlingResult",
    "HandlingSetup",
    "RampSteer",
    "RandomSteer",
    "SineSweep",
    "Slalom",
    "SteadyStateResult",
    "StepSteer",
    "as_setup",
    "load_maneuver",
    "maneuver_from_dict",
    "setup_for",
]
