"""Design-of-experiments samplers: full-factorial grid, Latin hypercube, scrambled Sobol sequence.

All samplers return design points as ``dict[variable name, value]`` in the units of the design keys;
LHS and Sobol draw in the unit cube (``scipy.stats.qmc``) and map each coordinate with the variable's
``from_unit`` (integer and categorical variables use equal-probability bins).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..core.errors import InputError

Point = dict[str, Any]
MAX_GRID_POINTS = 10_000_000


def canonical(value: Any) -> Any:
    """A hashable, JSON-stable form of a variable value (floats rounded to 12 significant digits)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(f"{float(value):.12g}")
    return str(value) if not isinstance(value, str) else value


def points_from_unit(variables: Sequence, unit: np.ndarray) -> list[Point]:
    """Map rows of a unit-cube sample (n, d) to design points."""
    return [{v.name: canonical(v.from_unit(float(u))) for v, u in zip(variables, row, strict=True)} for row in unit]


def full_factorial(variables: Sequence) -> list[Point]:
    """Every combination of the variables' grids (continuous: ``levels`` values from low to high)."""
    grids = [v.grid() for v in variables]
    n = int(np.prod([len(g) for g in grids], dtype=float))
    if n > MAX_GRID_POINTS:
        raise InputError(f"full-factorial grid has {n} points; accepted: <= {MAX_GRID_POINTS}", field="method")
    return [
        {v.name: canonical(x) for v, x in zip(variables, combo, strict=True)} for combo in itertools.product(*grids)
    ]


def latin_hypercube(variables: Sequence, n: int, seed: int = 0) -> list[Point]:
    """``n`` Latin-hypercube points (scipy ``qmc.LatinHypercube``, optimised for space filling off)."""
    from scipy.stats import qmc

    return points_from_unit(variables, qmc.LatinHypercube(d=len(variables), seed=seed).random(n))


def sobol_sequence(variables: Sequence, n: int, seed: int = 0) -> list[Point]:
    """``n`` points of a scrambled Sobol sequence (scipy ``qmc.Sobol``; powers of two are balanced)."""
    import warnings

    from scipy.stats import qmc

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "balance properties ... n not a power of 2" is informational
        unit = qmc.Sobol(d=len(variables), scramble=True, seed=seed).random(n)
    return points_from_unit(variables, unit)


def sweep_points(study) -> list[Point]:
    """Design points of a sweep study; duplicates (identical points) are removed, order kept."""
    m = study.method
    if m.sampler == "full_factorial":
        pts = full_factorial(study.variables)
    elif m.sampler == "lhs":
        pts = latin_hypercube(study.variables, m.n_samples, m.seed)
    else:
        pts = sobol_sequence(study.variables, m.n_samples, m.seed)
    return dedupe(pts)


def dedupe(points: list[Point]) -> list[Point]:
    """Remove repeated points (integer/categorical samplers can repeat), keeping the first occurrence."""
    seen: set[tuple] = set()
    out = []
    for p in points:
        key = tuple(sorted(p.items()))
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out
