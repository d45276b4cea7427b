"""Arguments given from Python: the one check of a finite number within a bound, and of a flat list of
numbers (a number, list or array)."""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InputError

# the bounds a number is checked against, as its message states them
_BOUNDS = {"": lambda v: True, "> 0": lambda v: v > 0, ">= 0": lambda v: v >= 0}


def check_finite(name: str, value: object, bound: str = "", field: str | None = None) -> None:
    """One-line InputError ``{name} = {value} must be a finite number[ {bound}]`` naming ``field`` (default
    ``name``) unless ``value`` is a finite real number (Python's or numpy's, not a bool) within ``bound`` (``""``: any, ``"> 0"``, ``">= 0"``)."""
    number = isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)  # numpy's too
    if not (number and math.isfinite(value) and _BOUNDS[bound](value)):
        must = f"must be a finite number {bound}" if bound else "must be a finite number"
        shown = repr(value) if isinstance(value, str | bool) else value  # '100' is text, True a switch
        raise InputError(f"{name} = {shown} {must}", field=name if field is None else field)


def flat_floats(value: object, field: str, noun: str, unit: str, most: int, per_noun: bool = True) -> np.ndarray:
    """``value`` (a number, list or array of numbers in ``unit``) as a 1-D float array of 1 to ``most`` values;
    one-line InputError naming ``field`` otherwise: ``{value!r} is not a list of numbers; accepted: {noun} in
    {unit}``, or ``{n} {noun} (shape ...); accepted: 1 to {most} [{noun}] in a flat list`` (``noun``, plural,
    repeated there with ``per_noun``). The values' own range is the caller's to check."""
    try:
        a = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{value!r} is not a list of numbers; accepted: {noun} in {unit}", field=field) from None
    if a.ndim != 1 or not 1 <= a.size <= most:
        counted = f"{most} {noun}" if per_noun else f"{most}"
        raise InputError(f"{a.size} {noun} (shape {a.shape}); accepted: 1 to {counted} in a flat list", field=field)
    return a
