"""Global sensitivity analysis with SALib (optional extra): Sobol indices or Morris elementary effects.

The SALib sample (Saltelli/Sobol sequence for ``sobol``, trajectories for ``morris``) is drawn in the
unit cube, mapped to the design variables like the sweeps (integer and categorical variables in
equal-probability bins) and evaluated through the store, so a sensitivity run resumes like a sweep.
Failed points are replaced by the mean of the completed ones for the analysis (their count is stored as
``n_imputed``; more than 10 % failed -> no analysis).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError, SimulationError
from .sampling import points_from_unit
from .space import SensitivityMethod
from .store import PointStatus

MAX_IMPUTED_FRAC = 0.10


def _salib():
    try:
        import SALib  # noqa: F401
    except ImportError:
        raise InputError("sensitivity studies need SALib (pip install 'evbench[studies]')", field="method") from None


def problem(variables) -> dict:
    """The SALib problem on the unit cube."""
    return {"num_vars": len(variables), "names": [v.name for v in variables], "bounds": [[0.0, 1.0]] * len(variables)}


def sample(variables, m: SensitivityMethod) -> np.ndarray:
    """Unit-cube SALib sample (rows = points)."""
    _salib()
    prob = problem(variables)
    if m.analysis == "sobol":
        from SALib.sample import sobol

        return sobol.sample(prob, m.n_base, calc_second_order=False, seed=m.seed)
    from SALib.sample import morris

    return morris.sample(prob, m.n_base, num_levels=m.morris_levels, seed=m.seed)


def run_sensitivity(session) -> dict:
    """Evaluate the SALib sample of ``session.study`` and store the indices under ``sensitivity``."""
    study = session.study
    m: SensitivityMethod = study.method  # type: ignore[assignment]
    unit = sample(study.variables, m)
    points = points_from_unit(study.variables, unit)
    rows = session.evaluate(points)
    ids = session.ids(points)
    prob = problem(study.variables)
    out: dict = {"analysis": m.analysis, "n_points": len(points), "indices": {}}
    for obj in study.objectives:
        y = np.array(
            [
                rows[i]["metrics"].get(obj.metric, math.nan) if rows[i]["status"] == PointStatus.COMPLETED else math.nan
                for i in ids
            ],
            dtype=float,
        )
        bad = ~np.isfinite(y)
        if bad.mean() > MAX_IMPUTED_FRAC:
            raise SimulationError(f"sensitivity of {obj.metric}: {int(bad.sum())} of {len(y)} evaluations failed")
        if bad.any():
            y[bad] = float(np.mean(y[~bad]))
        if m.analysis == "sobol":
            from SALib.analyze import sobol

            r = sobol.analyze(prob, y, calc_second_order=False, seed=m.seed)
            keys = ("S1", "S1_conf", "ST", "ST_conf")
        else:
            from SALib.analyze import morris

            r = morris.analyze(prob, unit, y, num_levels=m.morris_levels, seed=m.seed)
            keys = ("mu_star", "mu_star_conf", "sigma")
        ind = {"names": prob["names"], "n_imputed": int(bad.sum())}
        for k in keys:
            ind[k] = [float(v) if math.isfinite(float(v)) else 0.0 for v in np.asarray(r[k], dtype=float)]
        out["indices"][obj.metric] = ind
    session.store.set_analysis("sensitivity", out)
    return out
