"""Scientific benchmark of a fleet (Rosenberger et al., §5): deviations (eq. 3) -> 0-100 scores (eq. 4)
-> weights (Table 2 or eq. 5) -> Engineering score and a ranked fleet, with explanations.

- :mod:`.definition`: criteria and weights (data: ``data/benchmark/default.yaml``), surveys (eq. 5);
- :mod:`.scoring`: the pure scoring step, :func:`score_fleet`;
- :mod:`.run`: real values, simulation of the reference models, :func:`run_benchmark`;
- :mod:`.explain`: parameter swaps and energy breakdowns (typed explanations);
- :mod:`.result`: :class:`BenchmarkResult` and its parts (plot and HTML report in ``evbench.report``).
"""

from __future__ import annotations

from .definition import (
    DEFAULT_DEFINITION,
    BenchmarkDefinition,
    Criterion,
    Direction,
    MissingPolicy,
    Mode,
    load_definition,
    load_weights,
    survey_weights,
    votes_weights,
)
from .explain import energy_breakdowns, explain_fleet, explain_vehicle, parameter_swaps
from .result import (
    ROSENBERGER_TABLE3,
    BenchmarkResult,
    Contribution,
    CriterionExplanation,
    EnergyBreakdown,
    Explanation,
    ParameterSwap,
    SimulatedVehicle,
    VehicleScore,
)
from .run import DERIVED_REAL, real_value, run_benchmark, simulate
from .scoring import (
    SCORE_DEGENERATE,
    SCORE_MAX,
    SCORE_MIN,
    adapted_deviation_pct,
    deviation_pct,
    score_fleet,
    scores_from_adapted,
)

__all__ = [
    "DEFAULT_DEFINITION",
    "DERIVED_REAL",
    "ROSENBERGER_TABLE3",
    "SCORE_DEGENERATE",
    "SCORE_MAX",
    "SCORE_MIN",
    "BenchmarkDefinition",
    "BenchmarkResult",
    "Contribution",
    "Criterion",
    "CriterionExplanation",
    "Direction",
    "EnergyBreakdown",
    "Explanation",
    "MissingPolicy",
    "Mode",
    "ParameterSwap",
    "SimulatedVehicle",
    "VehicleScore",
    "adapted_deviation_pct",
    "deviation_pct",
    "energy_breakdowns",
    "explain_fleet",
    "explain_vehicle",
    "load_definition",
    "load_weights",
    "parameter_swaps",
    "real_value",
    "run_benchmark",
    "score_fleet",
    "scores_from_adapted",
    "simulate",
    "survey_weights",
    "votes_weights",
]
