"""Accepted values of the handling manoeuvres' parameters: one check for a manoeuvre read from data
(:func:`~evbench.maneuvers.handling.maneuver_from_dict`, the CLI's ``--set``) and one built in Python
(``RampSteer(speed_kmh=...)``), which every manoeuvre's ``check`` (called by ``run``) applies."""

from __future__ import annotations

import math
import numbers
from dataclasses import MISSING, fields

from ...core.errors import InputError
from ...models.quasi_static_speed import MOST_ACCEL_MPS2, TEST_SPEED_RANGE_KMH
from ...params.vehicle import LIFTOFF_REGEN_MAX_MPS2

# longest simulated run (s): the manoeuvres' own durations are seconds to a few minutes (a 5 km/h lane
# change about 140 s); a course of kilometres at walking pace would hold the command for many minutes
MAX_RUN_S = 600.0
MIN_TEST_SPEED_KMH = TEST_SPEED_RANGE_KMH[0]  # the lowest test speed of a manoeuvre (km/h)

# parameter pairs whose first value must be below the second (a sweep upwards, an acceleration)
ORDERED = (("f_start_hz", "f_end_hz"), ("start_speed_kmh", "end_speed_kmh"))


def check_order(maneuver: str, values: dict) -> None:
    """One-line InputError when a pair of :data:`ORDERED` parameters of ``maneuver`` is not increasing or
    a slalom course is longer than :data:`MAX_COURSE_M`."""
    if "n_cones" in values and "spacing_m" in values:
        length_m = (values["n_cones"] - 1) * values["spacing_m"]
        if length_m > MAX_COURSE_M:
            raise InputError(
                f"a course of {length_m:g} m ((n_cones - 1) x spacing_m); accepted: up to {MAX_COURSE_M:g} m",
                source=maneuver,
                field="spacing_m",
            )
    for lo_key, hi_key in ORDERED:
        if lo_key in values and hi_key in values and not values[lo_key] < values[hi_key]:
            raise InputError(
                f"{values[hi_key]:g} is not above {lo_key} = {values[lo_key]:g}; accepted: {hi_key} > {lo_key}",
                source=maneuver,
                field=hi_key,
            )


# accepted ranges of manoeuvre parameters by name suffix (the --speed range of the CLI for speeds; an
# acceleration up to 2 g, beyond the grip of any road tyre; steering frequencies up to 20 Hz, ten steering
# samples a period and far above a car's yaw and roll modes)
PARAMETER_RANGES = {
    "_kmh": TEST_SPEED_RANGE_KMH,
    "_deg_s": (1e-3, 3600.0),  # a rate, before the duration rule that its suffix also matches
    "_s": (1e-3, MAX_RUN_S),
    "_m": (1e-3, 10_000.0),
    "_mps2": (1e-3, MOST_ACCEL_MPS2),
    "_hz": (1e-2, 20.0),
}
# inclusive ranges of single parameters, checked instead of the suffix rule: a slalom needs two cones to
# weave, a lane two cones to have a length; a learning run is a whole re-run of the course
NAMED_RANGES = {
    "liftoff_regen_mps2": (0.0, LIFTOFF_REGEN_MAX_MPS2),
    "learning_runs": (0, 10),
    "n_cones": (2, 100),
    "cones_per_side": (2, 20),
    "run_up_m": (1e-3, 500.0),
    "step_lateral_accel_mps2": (0.05, 0.5),  # ISO 4138 discrete-steer method: increments of at most 0.5 m/s^2
}
# longest slalom course, first to last cone (m): the line through the cones is planned over its whole
# length before the run (a 10 km course held the command for minutes)
MAX_COURSE_M = 1000.0
# the values a text parameter accepts
CHOICES = {"direction": ("left-right", "right-left"), "method": ("ramp", "discrete")}


def check_parameter(maneuver: str, key: str, value, default, annotation: str = "", built: bool = False) -> None:
    """One-line InputError for a parameter of the wrong type (a switch that is not a boolean, a number that is
    not finite), not positive or out of range. An optional number (default None, ``annotation`` naming
    ``float``) is checked as a number unless it is left None. ``built``: a manoeuvre object built in Python,
    where a length, duration, rate or acceleration of zero is accepted (data and ``--set`` need > 0)."""

    if default is None:
        if value is None or "float" not in annotation:
            return
        default = 0.0
    if isinstance(default, bool):  # a switch (e.g. esc): only a boolean, never a truthy string
        if not isinstance(value, bool):
            raise InputError(
                f"{value!r} is not a switch value; accepted: true, false (on, off, yes, no)", source=maneuver, field=key
            )
        return
    if key in CHOICES and value not in CHOICES[key]:
        raise InputError(f"{value!r}; accepted: {', '.join(CHOICES[key])}", source=maneuver, field=key)
    if not isinstance(default, int | float):
        return
    if not isinstance(value, numbers.Real) or isinstance(value, bool) or not math.isfinite(value):
        raise InputError(f"{value!r} is not a finite number; accepted: a number", source=maneuver, field=key)
    if isinstance(default, int) and not float(value).is_integer():
        raise InputError(f"{value!r} is not a whole number", source=maneuver, field=key)
    if key in NAMED_RANGES:
        lo, hi = NAMED_RANGES[key]
        if not lo <= value <= hi:
            raise InputError(f"{value:g} outside the accepted range {lo:g}-{hi:g}", source=maneuver, field=key)
        return
    lo, hi = next((r for suffix, r in PARAMETER_RANGES.items() if key.endswith(suffix)), (0.0, math.inf))
    positive_only = key != "seed"
    if built and not key.endswith("_kmh"):  # built in Python: zero is a value (a line margin of 0 m)
        lo, positive_only = 0.0, False
    if (positive_only and value <= 0) or value < 0 or not lo <= value <= hi:
        lo_txt = f"{lo:g}" if lo > 0 else ("> 0" if positive_only else ">= 0")
        shown = f"{lo_txt}-{hi:g}" if math.isfinite(hi) else lo_txt
        raise InputError(f"{value:g} outside the accepted range {shown}", source=maneuver, field=key)


def check_fields(maneuver) -> None:
    """Every parameter of the manoeuvre object ``maneuver`` (a dataclass) checked as
    :func:`check_parameter` and :func:`check_order` check data (zero allowed except for speeds); one-line
    InputError naming the parameter."""
    name = getattr(maneuver, "name", None) or type(maneuver).__name__
    values = {}
    for f in fields(maneuver):
        value = getattr(maneuver, f.name)
        values[f.name] = value
        if f.default is not MISSING:
            check_parameter(name, f.name, value, f.default, str(f.type), built=True)
    check_order(name, values)
