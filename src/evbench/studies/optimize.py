"""Multi-objective design optimisation with pymoo (optional extra): NSGA-II by default.

Angerer et al. (2019), Fig. 1: design variables -> parameter adaption -> simulation -> objectives, inside the
optimiser's loop. Every variable is encoded in [0, 1] (integer and categorical variables decode through
equal-probability bins, so SBX crossover and polynomial mutation work on mixed spaces). Each generation
is one batch on the executor; points already in the store are not re-evaluated, so a killed optimisation
re-run with the same seed replays the cached generations and continues. Constraints enter as
``g = violation <= 0``; a failed evaluation gets a penalty (``FAILED_PENALTY``) on all objectives and
constraints so it never enters the front.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from .sampling import points_from_unit
from .space import OptimizeMethod
from .store import PointStatus

FAILED_PENALTY = 1e9


def run_optimization(session) -> dict:
    """Run NSGA-II on ``session.study``; stores the final front under ``optimization``."""
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize
    except ImportError:
        raise InputError("optimize studies need pymoo (pip install 'evbench[studies]')", field="method") from None
    study = session.study
    m: OptimizeMethod = study.method  # type: ignore[assignment]
    variables = study.variables
    objectives, constraints = study.objectives, study.constraints
    history: list[dict] = []

    class _Problem(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=len(variables), n_obj=len(objectives), n_ieq_constr=len(constraints), xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            points = points_from_unit(variables, np.asarray(x))
            rows = session.evaluate(points)
            ids = session.ids(points)
            f = np.full((len(points), len(objectives)), FAILED_PENALTY)
            g = np.full((len(points), max(len(constraints), 1)), FAILED_PENALTY)
            for i, pid in enumerate(ids):
                r = rows[pid]
                if r["status"] != PointStatus.COMPLETED:
                    continue
                met = r["metrics"]
                f[i] = [o.minimised(met[o.metric]) for o in objectives]
                g[i, : len(constraints)] = [c.violation(met[c.metric]) for c in constraints] or [0.0]
            out["F"] = f
            if constraints:
                out["G"] = g[:, : len(constraints)]
            history.append(
                {"n": len(points), "n_failed": int(sum(rows[p]["status"] != PointStatus.COMPLETED for p in ids))}
            )

    algorithm = NSGA2(pop_size=m.population)
    res = minimize(_Problem(), algorithm, ("n_gen", m.generations), seed=m.seed, verbose=False)
    front_ids: list[str] = []
    if res.X is not None:
        x = np.atleast_2d(res.X)
        front_ids = session.ids(points_from_unit(variables, x))
    summary = {
        "algorithm": m.algorithm,
        "population": m.population,
        "generations": m.generations,
        "front": front_ids,
        "batches": history,
    }
    session.store.set_analysis("optimization", summary)
    return summary
