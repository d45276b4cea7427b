"""Scientific benchmark of a fleet (seed 004 §5): deviations (eq. 3) -> 0-100 scores (eq. 4) -> weights
(Table 2 or eq. 5) -> Engineering score and a ranked fleet.

Each criterion compares the value simulated on the vehicle's state-of-the-art reference model
(``x_sim``, a metric of :func:`evbench.evaluate.evaluation.evaluate`) with the measured value of the real
car (``x_real``, a field of ``Vehicle.real``). The benchmark definition (criteria, weights) is data:
``data/benchmark/default.yaml``; users pass their own with ``definition=`` / ``--definition``.

Missing values are never faked: a criterion without a simulated metric or a real value is either
excluded for that vehicle with its weight renormalised (``missing="exclude"``, the default) or scored at
the fleet median of the adapted deviations (``missing="median"``); both are reported per vehicle.
"""

from __future__ import annotations

import csv
import math
import statistics
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path

import yaml

from ..core.errors import EvbenchError, InputError
from ..core.units import J_PER_KWH
from ..params.vehicle import Vehicle
from .evaluation import PROVIDERS, EvaluationSettings, evaluate

DEFAULT_DEFINITION = "benchmark/default.yaml"
SEED_TABLE3 = "benchmark/seed004_table3.yaml"  # validation data: Engineering scores of seed 004 Table 3
SCORE_MIN = 0.0  # S(min Δx), eq. 4
SCORE_MAX = 100.0  # S(max Δx), eq. 4
SCORE_DEGENERATE = 50.0  # all vehicles share one adapted deviation: no scale, every vehicle gets the middle


class Direction(StrEnum):
    """Whether a smaller or a larger measured value is better (higher-is-better flips eq. 3, §5.2)."""

    LOWER_IS_BETTER = "lower_is_better"
    HIGHER_IS_BETTER = "higher_is_better"


class MissingPolicy(StrEnum):
    """What a vehicle without a value for a criterion gets."""

    EXCLUDE = "exclude"  # no score; its weight is spread over the vehicle's other criteria
    MEDIAN = "median"  # scored at the fleet median of the adapted deviations


class Mode(StrEnum):
    """Which vehicle is simulated: the reference model (seed's method), the vehicle as given, or auto."""

    AUTO = "auto"  # reference model when evbench.design.reference exists, else specified (with a note)
    REFERENCE = "reference"
    SPECIFIED = "specified"


@dataclass(frozen=True)
class Criterion:
    """One evaluation criterion of the benchmark definition."""

    name: str
    label: str
    unit: str
    metric: str  # evaluate() metric key of the simulated value
    real: str  # Vehicle.real field, or "derived:<name>"
    direction: Direction
    weight_key: str
    group: str  # performance | comfort
    provider: str | None = None


@dataclass(frozen=True)
class BenchmarkDefinition:
    """Criteria, the default weights (normalised to sum 1) and display labels of the weight keys."""

    criteria: tuple[Criterion, ...]
    weights: dict[str, float]
    weight_labels: dict[str, str]
    source: str = ""

    @property
    def weight_keys(self) -> list[str]:
        """Weight keys in definition order."""
        keys: list[str] = []
        for c in self.criteria:
            if c.weight_key not in keys:
                keys.append(c.weight_key)
        return keys

    def criteria_of(self, weight_key: str) -> list[Criterion]:
        """Criteria counting towards one weight key (H61-1 and H61-2 -> head_space)."""
        return [c for c in self.criteria if c.weight_key == weight_key]

    def group_of(self, weight_key: str) -> str:
        """Group (performance/comfort) of a weight key."""
        return self.criteria_of(weight_key)[0].group


# ----------------------------------------------------------------------------------------------- input


def _read_yaml(path: Path) -> dict:
    try:
        with path.open(encoding="utf-8") as fh:
            data = yaml.safe_load(fh)
    except FileNotFoundError:
        raise InputError("file not found", source=str(path)) from None
    except yaml.YAMLError as exc:
        raise InputError(f"not valid YAML ({str(exc).splitlines()[0]})", source=str(path)) from None
    if not isinstance(data, dict):
        raise InputError("expected a YAML mapping at the top level", source=str(path))
    return data


def _normalise(weights: Mapping[str, float], source: str) -> dict[str, float]:
    out = {}
    for k, v in weights.items():
        try:
            w = float(v)
        except (TypeError, ValueError):
            raise InputError(f"weight must be a number >= 0, got {v!r}", source=source, field=f"weights.{k}") from None
        if not math.isfinite(w) or w < 0:
            raise InputError(f"weight must be a finite number >= 0, got {v!r}", source=source, field=f"weights.{k}")
        out[str(k)] = w
    total = sum(out.values())
    if total <= 0:
        raise InputError("weights must not all be zero", source=source, field="weights")
    return {k: v / total for k, v in out.items()}


def load_definition(path: str | Path | None = None) -> BenchmarkDefinition:
    """Read a benchmark definition YAML (default: the shipped seed-004 definition with Table 2 weights)."""
    from ..data.registry import data_path

    p = Path(path) if path is not None else data_path(DEFAULT_DEFINITION)
    src = str(p)
    data = _read_yaml(p)
    raw = data.get("criteria")
    if not isinstance(raw, list) or not raw:
        raise InputError("needs a non-empty list 'criteria'", source=src, field="criteria")
    criteria = []
    required = ("name", "metric", "real", "direction")
    for i, c in enumerate(raw):
        if not isinstance(c, dict):
            raise InputError("each criterion must be a mapping", source=src, field=f"criteria[{i}]")
        for key in required:
            if not c.get(key):
                raise InputError(f"missing '{key}'", source=src, field=f"criteria[{i}].{key}")
        try:
            direction = Direction(c["direction"])
        except ValueError:
            raise InputError(
                f"direction {c['direction']!r} not one of {', '.join(d.value for d in Direction)}",
                source=src,
                field=f"criteria[{i}].direction",
            ) from None
        group = str(c.get("group", "performance"))
        name = str(c["name"])
        criteria.append(
            Criterion(
                name=name,
                label=str(c.get("label", name)),
                unit=str(c.get("unit", "")),
                metric=str(c["metric"]),
                real=str(c["real"]),
                direction=direction,
                weight_key=str(c.get("weight_key", name)),
                group=group,
                provider=str(c["provider"]) if c.get("provider") else None,
            )
        )
    names = [c.name for c in criteria]
    if len(set(names)) != len(names):
        raise InputError("criterion names must be unique", source=src, field="criteria")
    keys = list(dict.fromkeys(c.weight_key for c in criteria))
    clash = set(names) & set(keys) - {c.name for c in criteria if c.weight_key == c.name}
    if clash:
        raise InputError(f"weight keys {sorted(clash)} clash with criterion names", source=src, field="criteria")
    weights_raw = data.get("weights") or {k: 1.0 for k in keys}
    if not isinstance(weights_raw, dict):
        raise InputError("'weights' must map weight keys to numbers", source=src, field="weights")
    weights = _check_weight_keys(_normalise(weights_raw, src), keys, src)
    labels = {k: str((data.get("weight_labels") or {}).get(k, k)) for k in keys}
    return BenchmarkDefinition(tuple(criteria), weights, labels, source=src)


def _check_weight_keys(weights: dict[str, float], keys: Sequence[str], source: str) -> dict[str, float]:
    unknown = sorted(set(weights) - set(keys))
    if unknown:
        raise InputError(f"unknown weight keys {unknown}; accepted: {', '.join(keys)}", source=source, field="weights")
    lacking = [k for k in keys if k not in weights]
    if lacking:
        raise InputError(f"no weight for {lacking}; give all of: {', '.join(keys)}", source=source, field="weights")
    return {k: weights[k] for k in keys}


def survey_weights(rankings: Sequence[Sequence[str]], keys: Sequence[str] | None = None) -> dict[str, float]:
    """Weights from a ranking survey, seed 004 eq. 5: ``w_x = Σ_i N_x,i (n+1-i) / (p Σ_i i)``.

    ``rankings``: one list per participant, weight keys by descending importance (position i = 1 is the
    most important). ``N_x,i`` counts the participants that put ``x`` at position ``i``; ``n`` is the
    number of criteria and ``p`` the number of participants, so the weights sum to 1.
    """
    if not rankings:
        raise InputError("a survey needs at least one participant's ranking", field="rankings")
    keys = list(keys) if keys is not None else list(dict.fromkeys(rankings[0]))
    n = len(keys)
    p = len(rankings)
    votes = {k: [0] * n for k in keys}  # N_x,i with i = position index + 1
    for j, ranking in enumerate(rankings):
        if sorted(ranking) != sorted(keys):
            raise InputError(
                f"participant {j + 1} must rank each of {', '.join(keys)} exactly once", field=f"rankings[{j}]"
            )
        for pos, key in enumerate(ranking):
            votes[key][pos] += 1
    return votes_weights(votes, participants=p)


def votes_weights(votes: Mapping[str, Sequence[int]], participants: int | None = None) -> dict[str, float]:
    """Eq. 5 of seed 004 from the vote table ``N_x,i`` (``votes[x][i-1]``); ``participants`` p defaults to
    the number of votes at rank 1."""
    keys = list(votes)
    n = len(keys)
    if n == 0:
        raise InputError("empty vote table", field="votes")
    for k, row in votes.items():
        if len(row) != n or any((not isinstance(v, int)) or v < 0 for v in row):
            raise InputError(f"votes for {k} must be {n} non-negative integers (one per rank)", field=f"votes.{k}")
    p = participants if participants is not None else sum(votes[k][0] for k in keys)
    if p <= 0:
        raise InputError("the survey has no participants", field="votes")
    denominator = p * sum(range(1, n + 1))  # p Σ_{i=1..n} i
    return {k: sum(votes[k][i - 1] * (n + 1 - i) for i in range(1, n + 1)) / denominator for k in keys}


def load_weights(path: str | Path, definition: BenchmarkDefinition) -> dict[str, float]:
    """Weights from a file: YAML ``weights: {key: number}`` (normalised), a YAML survey ``rankings:``
    (list of rankings) or ``votes:`` (``N_x,i`` table) turned into weights by eq. 5, or a CSV survey with one
    participant per row (weight keys by descending importance)."""
    p = Path(path)
    src = str(p)
    keys = definition.weight_keys
    if p.suffix.lower() == ".csv":
        try:
            with p.open(encoding="utf-8", newline="") as fh:
                rows = [[c.strip() for c in row if c.strip()] for row in csv.reader(fh)]
        except FileNotFoundError:
            raise InputError("file not found", source=src) from None
        rows = [r for r in rows if r and not r[0].startswith("#")]
        if rows and not set(rows[0]) <= set(keys):  # header row (rank_1, rank_2, ...)
            rows = rows[1:]
        return _survey_checked(rows, keys, src)
    data = _read_yaml(p)
    if "weights" in data:
        if not isinstance(data["weights"], dict):
            raise InputError("'weights' must map weight keys to numbers", source=src, field="weights")
        return _check_weight_keys(_normalise(data["weights"], src), keys, src)
    if "rankings" in data:
        return _survey_checked(data["rankings"], keys, src)
    if "votes" in data:
        votes = data["votes"]
        if not isinstance(votes, dict):
            raise InputError("'votes' must map weight keys to vote counts per rank", source=src, field="votes")
        try:
            w = votes_weights(votes, data.get("participants"))
        except InputError as exc:
            raise InputError(str(exc), source=src) from None
        return _check_weight_keys(w, keys, src)
    raise InputError("expected one of 'weights', 'rankings' or 'votes'", source=src)


def _survey_checked(rankings, keys: Sequence[str], src: str) -> dict[str, float]:
    if not isinstance(rankings, list) or not all(isinstance(r, list) for r in rankings):
        raise InputError("'rankings' must be a list of lists of weight keys", source=src, field="rankings")
    try:
        return survey_weights(rankings, keys)
    except InputError as exc:
        raise InputError(str(exc), source=src) from None


# ------------------------------------------------------------------------------------------ scoring


def deviation_pct(sim: float, real: float) -> float:
    """Eq. 3 of seed 004: Δx = (x_sim - x_real) / x_real · 100 %. Positive: the real car realises a lower
    value than its reference model."""
    return (sim - real) / real * 100.0


def adapted_deviation_pct(deviation: float, direction: Direction) -> float:
    """Sign-adapted deviation (§5.2): larger = better realised in the real car. For lower-is-better
    criteria (times, consumption) a positive Δx is good; for higher-is-better ones the sign flips."""
    return deviation if direction == Direction.LOWER_IS_BETTER else -deviation


def scores_from_adapted(adapted: Mapping[str, float]) -> dict[str, float]:
    """Eq. 4 of seed 004: linear map of the adapted deviations onto [0, 100] between the fleet's min
    (0 points) and max (100 points). All equal -> every vehicle gets 50 (no scale)."""
    if not adapted:
        return {}
    lo, hi = min(adapted.values()), max(adapted.values())
    if hi - lo <= 1e-12 * max(1.0, abs(hi)):
        return {k: SCORE_DEGENERATE for k in adapted}
    slope = (SCORE_MAX - SCORE_MIN) / (hi - lo)
    # clamp only against round-off: the min and max vehicle get exactly 0 and 100
    return {k: min(SCORE_MAX, max(SCORE_MIN, SCORE_MIN + (a - lo) * slope)) for k, a in adapted.items()}


@dataclass
class VehicleScore:
    """Benchmark result of one vehicle (scores in points 0-100, deviations in %)."""

    id: str
    name: str
    mode: str
    engineering_score: float | None = None
    performance_score: float | None = None
    comfort_score: float | None = None
    rank: int | None = None
    scores: dict[str, float] = field(default_factory=dict)  # criteria + combined weight keys (Z, X)
    deviations_pct: dict[str, float] = field(default_factory=dict)  # eq. 3, raw sign
    adapted_pct: dict[str, float] = field(default_factory=dict)  # sign-adapted (higher = better)
    sim: dict[str, float] = field(default_factory=dict)
    real: dict[str, float] = field(default_factory=dict)
    missing: dict[str, str] = field(default_factory=dict)  # criterion -> reason (no value)
    imputed: list[str] = field(default_factory=list)  # criteria scored at the fleet median
    weights_used: dict[str, float] = field(default_factory=dict)  # renormalised over available keys
    weight_coverage: float = 0.0  # share of the full weight that this vehicle's scores cover
    price_eur: float | None = None
    notes: list[str] = field(default_factory=list)

    def to_json(self) -> dict:
        """JSON object of one vehicle in ``evbench benchmark --json``."""
        return {
            "id": self.id,
            "name": self.name,
            "rank": self.rank,
            "engineering_score": self.engineering_score,
            "performance_score": self.performance_score,
            "comfort_score": self.comfort_score,
            "scores": self.scores,
            "deviations_pct": self.deviations_pct,
            "adapted_deviations_pct": self.adapted_pct,
            "simulated": self.sim,
            "real": self.real,
            "missing": self.missing,
            "imputed_at_median": self.imputed,
            "weights_used": self.weights_used,
            "weight_coverage": self.weight_coverage,
            "mode": self.mode,
            "notes": self.notes,
        }


@dataclass
class BenchmarkResult:
    """A scored fleet: vehicles ranked by Engineering score, the weights, skipped criteria, explanations."""

    vehicles: list[VehicleScore]
    weights: dict[str, float]
    definition: BenchmarkDefinition
    missing_policy: str
    skipped: list[dict] = field(default_factory=list)
    min_coverage: float = 0.5
    explanations: dict[str, dict] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def vehicle(self, vehicle_id: str) -> VehicleScore:
        """The entry of one vehicle."""
        for v in self.vehicles:
            if v.id == vehicle_id:
                return v
        raise KeyError(vehicle_id)

    @property
    def price_fit(self) -> dict[str, float] | None:
        """Linear fit of Engineering score over price (Fig. 21) of the ranked vehicles: slope per 1000 EUR,
        R²; None with fewer than 3 ranked vehicles with a price."""
        pts = [(v.price_eur, v.engineering_score) for v in self.vehicles if v.price_eur and v.rank is not None]
        if len(pts) < 3:
            return None
        xs, ys = [p[0] / 1e3 for p in pts], [p[1] for p in pts]
        mx, my = statistics.fmean(xs), statistics.fmean(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        if sxx <= 0:
            return None
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx
        intercept = my - slope * mx
        ss_res = sum((y - (intercept + slope * x)) ** 2 for x, y in zip(xs, ys, strict=True))
        ss_tot = sum((y - my) ** 2 for y in ys)
        r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 0.0
        return {"n": float(len(pts)), "slope_points_per_keur": slope, "intercept_points": intercept, "r2": r2}

    @property
    def seed_comparison(self) -> dict | None:
        """Validation against seed 004 Table 3: the vehicles of this fleet that are in the seed's
        benchmark, their seed and evbench Engineering scores, and the Spearman rank correlation (None
        with fewer than 3 common vehicles). The seed ranked 18 cars on its own real data, so the scale
        differs; only the order is comparable."""
        from ..data.registry import data_path

        with data_path(SEED_TABLE3).open(encoding="utf-8") as fh:
            seed = yaml.safe_load(fh)["engineering_score"]
        rows = [{"id": v.id, "seed_score": float(seed[v.id]), "evbench_score": v.engineering_score, "rank": v.rank}
                for v in self.vehicles if v.id in seed and v.engineering_score is not None]  # fmt: skip
        if len(rows) < 3:
            return None
        from scipy.stats import spearmanr

        rho = spearmanr([r["seed_score"] for r in rows], [r["evbench_score"] for r in rows]).statistic
        return {"n": len(rows), "spearman_rho": float(rho) if math.isfinite(rho) else 0.0, "vehicles": rows}

    @property
    def metrics(self) -> dict[str, float]:
        """Summary numbers (finite floats): best/worst/mean Engineering score, vehicles scored."""
        es = [v.engineering_score for v in self.vehicles if v.engineering_score is not None]
        out = {
            "vehicles_scored": float(len(es)),
            "criteria_skipped": float(sum(1 for s in self.skipped if s.get("vehicle") is None)),
        }
        if es:
            out |= {
                "engineering_score_max": max(es),
                "engineering_score_min": min(es),
                "engineering_score_mean": statistics.fmean(es),
            }
        fit = self.price_fit
        if fit:
            out["price_r2"] = fit["r2"]
        return out

    def to_json(self) -> dict:
        """The JSON object of ``evbench benchmark --json``."""
        out = {
            "vehicles": [v.to_json() for v in self.vehicles],
            "weights": self.weights,
            "weight_labels": self.definition.weight_labels,
            "criteria": [
                {
                    "name": c.name,
                    "label": c.label,
                    "unit": c.unit,
                    "metric": c.metric,
                    "real": c.real,
                    "direction": c.direction.value,
                    "weight_key": c.weight_key,
                    "group": c.group,
                }
                for c in self.definition.criteria
            ],  # fmt: skip
            "missing_policy": self.missing_policy,
            "min_coverage": self.min_coverage,
            "skipped": self.skipped,
            "explanations": self.explanations,
            "notes": self.notes,
        }
        fit = self.price_fit
        if fit:
            out["price_fit"] = fit
        comparison = self.seed_comparison
        if comparison:
            out["seed_comparison"] = comparison
        return out

    def to_dataframe(self):
        """Ranking table: one row per vehicle (rank, id, Engineering/performance/comfort score, weight-key
        scores in points, deviations in %)."""
        import pandas as pd

        keys = list(self.weights)
        rows = []
        for v in self.vehicles:
            row = {"rank": v.rank, "id": v.id, "name": v.name, "engineering_score": v.engineering_score,
                   "performance_score": v.performance_score, "comfort_score": v.comfort_score,
                   "weight_coverage": v.weight_coverage}  # fmt: skip
            row |= {f"score_{k}": v.scores.get(k) for k in keys}
            row |= {f"deviation_{c.name}_pct": v.deviations_pct.get(c.name) for c in self.definition.criteria}
            rows.append(row)
        return pd.DataFrame(rows)

    def write_csv(self, path: str | Path) -> Path:
        """Write the ranking table as CSV; returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        self.to_dataframe().to_csv(p, index=False, float_format="%.3f")
        return p

    def plot(self, ax=None):
        """Bar chart of the Engineering score ranking; returns (fig, ax)."""
        from ..report.benchmark_report import plot_ranking

        return plot_ranking(self, ax=ax)


def score_fleet(
    entries: Sequence[VehicleScore],
    definition: BenchmarkDefinition,
    weights: Mapping[str, float] | None = None,
    missing: MissingPolicy | str = MissingPolicy.EXCLUDE,
    min_coverage: float = 0.5,
) -> BenchmarkResult:
    """Score a fleet whose ``entries`` carry ``sim`` and ``real`` values per criterion name (and
    ``missing`` reasons): deviations (eq. 3), adapted deviations, scores (eq. 4), Z/X combination (§5.3.2),
    weighted Engineering score and sub-scores, ranking. Pure; no simulation.

    Vehicles whose scores cover less than ``min_coverage`` of the weight of the criteria scored in this
    fleet get an Engineering score but no rank (listed after the ranked ones): a car with one known
    criterion must not top the ranking."""
    if not 0.0 <= min_coverage <= 1.0:
        raise InputError(f"min_coverage {min_coverage} outside 0-1", field="--min-coverage")
    try:
        missing = MissingPolicy(missing)
    except ValueError:
        raise InputError(f"missing policy {missing!r} not one of exclude, median", field="--missing") from None
    weights = _check_weight_keys(
        _normalise(weights or definition.weights, "weights"), definition.weight_keys, "weights"
    )
    skipped: list[dict] = []
    for e in entries:
        for c in definition.criteria:
            s, r = e.sim.get(c.name), e.real.get(c.name)
            if s is not None and r is not None:
                e.deviations_pct[c.name] = deviation_pct(s, r)
                e.adapted_pct[c.name] = adapted_deviation_pct(e.deviations_pct[c.name], c.direction)
                e.missing.pop(c.name, None)
            elif c.name not in e.missing:
                e.missing[c.name] = "no simulated value" if s is None else "no real value"

    active: list[Criterion] = []
    for c in definition.criteria:
        have = {e.id: e.adapted_pct[c.name] for e in entries if c.name in e.adapted_pct}
        if len(have) < 2:
            n_sim = sum(1 for e in entries if c.name in e.sim)
            n_real = sum(1 for e in entries if c.name in e.real)
            if n_real == 0:
                why = f"no real value for any vehicle ({c.real})"
            elif n_sim == 0:
                why = "; ".join(sorted({e.missing.get(c.name, "") for e in entries} - {""})) or "no simulated value"
            else:
                why = f"only {len(have)} vehicle(s) with both simulated and real values; eq. 4 needs 2 or more"
            skipped.append({"criterion": c.name, "vehicle": None, "reason": why})
            for e in entries:
                e.scores.pop(c.name, None)
                e.adapted_pct.pop(c.name, None)
                e.missing.setdefault(c.name, "criterion skipped for the fleet")
            continue
        active.append(c)
        scored = scores_from_adapted(have)
        if missing == MissingPolicy.MEDIAN:
            med = statistics.median(have.values())
            lo, hi = min(have.values()), max(have.values())
            s_med = scores_from_adapted({"_lo": lo, "_hi": hi, "_med": med})["_med"] if hi > lo else SCORE_DEGENERATE
        for e in entries:
            if e.id in scored:
                e.scores[c.name] = scored[e.id]
            elif missing == MissingPolicy.MEDIAN:
                e.scores[c.name] = s_med
                e.imputed.append(c.name)
                skipped.append({"criterion": c.name, "vehicle": e.id,
                                "reason": f"{e.missing[c.name]}: scored at the fleet median"})  # fmt: skip
            else:
                skipped.append({"criterion": c.name, "vehicle": e.id,
                                "reason": f"{e.missing[c.name]}: excluded, weights renormalised"})  # fmt: skip

    active_names = {c.name for c in active}
    active_weight = sum(w for k, w in weights.items() if any(c.weight_key == k for c in active))
    for e in entries:
        # Z score = mean of H61-1 and H61-2 scores, X score = L50-2 score (§5.3.2): one score per weight key
        for key in definition.weight_keys:
            parts = [
                e.scores[c.name] for c in definition.criteria_of(key) if c.name in active_names and c.name in e.scores
            ]
            if parts:
                e.scores[key] = statistics.fmean(parts)
        avail = {k: w for k, w in weights.items() if k in e.scores}
        total = sum(avail.values())
        e.weight_coverage = total / active_weight if active_weight > 0 else 0.0
        if total > 0:
            e.weights_used = {k: w / total for k, w in avail.items()}
            e.engineering_score = sum(e.weights_used[k] * e.scores[k] for k in e.weights_used)
        for group, attr in (("performance", "performance_score"), ("comfort", "comfort_score")):
            g = {k: w for k, w in avail.items() if definition.group_of(k) == group}
            if sum(g.values()) > 0:
                setattr(e, attr, sum(w * e.scores[k] for k, w in g.items()) / sum(g.values()))

    def rankable(e: VehicleScore) -> bool:
        return e.engineering_score is not None and e.weight_coverage >= min_coverage - 1e-12

    ranked = sorted(
        entries, key=lambda e: (not rankable(e), e.engineering_score is None, -(e.engineering_score or 0.0), e.id)
    )
    for i, e in enumerate(ranked):
        if rankable(e):
            e.rank = i + 1
        elif e.engineering_score is not None:
            e.notes.append(
                f"not ranked: its scores cover {e.weight_coverage:.0%} of the fleet's scored weight "
                f"(minimum {min_coverage:.0%})"
            )
        else:
            e.notes.append("not ranked: no criterion could be scored")
    out = BenchmarkResult(ranked, dict(weights), definition, missing.value, skipped=skipped)
    out.min_coverage = min_coverage
    return out


# ------------------------------------------------------------------------------------- real values


def _derived_ecotest_range_km(vehicle: Vehicle) -> tuple[float | None, str]:
    """Real Ecotest range = net battery energy of the real car / real Ecotest consumption (ADAC's
    consumption includes charging losses, so this range is conservative by the charging efficiency)."""
    cons = vehicle.real.ecotest_consumption_kwh_100km
    if cons is None:
        return None, "no real value (real.ecotest_consumption_kwh_100km)"
    return vehicle.battery.net_energy_j / J_PER_KWH / cons * 100.0, ""


DERIVED_REAL: dict[str, Callable[[Vehicle], tuple[float | None, str]]] = {
    "ecotest_range_km": _derived_ecotest_range_km,
}


def real_value(vehicle: Vehicle, criterion: Criterion) -> tuple[float | None, str]:
    """Measured value of ``criterion`` for the real car and, when missing, the reason."""
    if criterion.real.startswith("derived:"):
        name = criterion.real.split(":", 1)[1]
        fn = DERIVED_REAL.get(name)
        if fn is None:
            raise InputError(f"unknown derived real value {name!r}; accepted: {', '.join(DERIVED_REAL)}",
                             field=f"criteria.{criterion.name}.real")  # fmt: skip
        return fn(vehicle)
    if criterion.real not in type(vehicle.real).model_fields:
        return None, f"no real value field real.{criterion.real} in the vehicle data"
    value = getattr(vehicle.real, criterion.real)
    if value is None:
        return None, f"no real value (real.{criterion.real})"
    return float(value), ""


# -------------------------------------------------------------------------------------- simulation


def default_reference_fn() -> Callable[[Vehicle], Vehicle] | None:
    """``evbench.design.reference.reference_vehicle`` when that module exists, else None."""
    try:
        from ..design.reference import reference_vehicle
    except ImportError as exc:
        if "reference" in str(exc):
            return None
        raise
    return reference_vehicle


def provider_settings(settings: EvaluationSettings, provider: str) -> EvaluationSettings:
    """``settings`` restricted to one provider, always on the vehicle as given (the benchmark builds the
    reference model itself, so evaluate() must not build it a second time)."""
    extra = {"mode": "specified"} if hasattr(settings, "mode") else {}
    return replace(settings, providers=(provider,), **extra)


@dataclass
class SimulatedVehicle:
    """A simulated (reference or specified) vehicle with its metrics and which provider gave each key."""

    real_vehicle: Vehicle
    sim_vehicle: Vehicle
    mode: str
    metrics: dict[str, float]
    key_provider: dict[str, str]
    failures: dict[str, str]
    notes: list[str] = field(default_factory=list)


def simulate(
    vehicle: Vehicle,
    definition: BenchmarkDefinition,
    reference_fn: Callable[[Vehicle], Vehicle] | None,
    settings: EvaluationSettings | None = None,
    criteria: Sequence[Criterion] | None = None,
) -> SimulatedVehicle:
    """Build the reference model (or keep the vehicle as specified when ``reference_fn`` is None) and
    pull the metrics of ``criteria`` (default: all of the definition) through :func:`evaluate`, one
    provider at a time (the hinted providers first, then the remaining registered ones only while a
    needed metric is still missing)."""
    settings = settings or EvaluationSettings()
    notes: list[str] = []
    mode = Mode.SPECIFIED.value
    sim_vehicle = vehicle
    if reference_fn is not None:
        try:
            ref = reference_fn(vehicle)
            sim_vehicle = ref[0] if isinstance(ref, tuple) else ref  # reference_vehicle returns (vehicle, ...)
            mode = Mode.REFERENCE.value
        except EvbenchError as exc:
            notes.append(f"reference model failed ({exc}); simulated as specified")
    criteria = definition.criteria if criteria is None else criteria
    needed = {c.metric for c in criteria}
    hinted = [c.provider for c in criteria if c.provider in PROVIDERS]
    order = list(dict.fromkeys(hinted)) + [p for p in PROVIDERS if p not in hinted]
    metrics: dict[str, float] = {}
    key_provider: dict[str, str] = {}
    failures: dict[str, str] = {}
    for name in order:
        if name not in hinted and needed <= set(metrics):
            break  # also when nothing is needed: no provider runs
        try:
            ev = evaluate(sim_vehicle, provider_settings(settings, name))
        except Exception as exc:  # a crashing provider must not take the whole benchmark down: report it
            failures[name] = f"provider crashed: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
            notes.append(f"provider '{name}' crashed on {vehicle.id} ({type(exc).__name__}); its metrics are missing")
            continue
        for k, v in ev.metrics.items():
            metrics.setdefault(k, v)
            key_provider.setdefault(k, name)
        failures |= ev.failures
    return SimulatedVehicle(vehicle, sim_vehicle, mode, metrics, key_provider, failures, notes)


def _entry(sv: SimulatedVehicle, definition: BenchmarkDefinition) -> VehicleScore:
    v = sv.real_vehicle
    e = VehicleScore(id=v.id, name=v.name, mode=sv.mode, price_eur=v.real.price_eur, notes=list(sv.notes))
    for c in definition.criteria:
        s = sv.metrics.get(c.metric)
        r, why = real_value(v, c)
        if s is not None:
            e.sim[c.name] = s
        if r is not None:
            e.real[c.name] = r
        if r is None:
            e.missing[c.name] = why
        elif s is None:
            fails = [f"{k}: {m}" for k, m in sv.failures.items() if k.split(".")[0] == (c.provider or "")]
            if c.provider and c.provider not in PROVIDERS:
                e.missing[c.name] = (
                    f"metric {c.metric} not produced by any registered provider (expected from '{c.provider}')"
                )
            elif fails:
                e.missing[c.name] = f"simulation of {c.metric} failed ({'; '.join(fails)})"
            else:
                e.missing[c.name] = f"metric {c.metric} not produced by any registered provider"
    return e


def run_benchmark(
    vehicles: Iterable[Vehicle],
    definition: BenchmarkDefinition | None = None,
    weights: Mapping[str, float] | None = None,
    missing: MissingPolicy | str = MissingPolicy.EXCLUDE,
    mode: Mode | str = Mode.AUTO,
    min_coverage: float = 0.5,
    explain: bool = True,
    reference_fn: Callable[[Vehicle], Vehicle] | None = None,
    settings: EvaluationSettings | None = None,
) -> BenchmarkResult:
    """Benchmark a fleet (seed 004 §5): simulate each vehicle's reference model, compare with the real
    values, score, weight and rank; with ``explain`` add the parameter-swap explanations and the energy
    breakdowns per cycle (``result.explanations``).

    ``weights`` (weight key -> number, normalised) default to the definition's (Table 2); ``mode``
    ``reference`` needs ``evbench.design.reference`` (or ``reference_fn``), ``specified`` simulates the
    vehicles as given, ``auto`` picks reference when available. ``min_coverage``: see :func:`score_fleet`.
    """
    vehicles = list(vehicles)
    if len(vehicles) < 2:
        raise InputError(f"a benchmark needs at least 2 vehicles, got {len(vehicles)}", field="vehicles")
    ids = [v.id for v in vehicles]
    if len(set(ids)) != len(ids):
        raise InputError("vehicle ids must be unique in a benchmark", field="vehicles")
    definition = definition or load_definition()
    try:
        mode = Mode(mode)
    except ValueError:
        raise InputError(f"mode {mode!r} not one of auto, reference, specified", field="--mode") from None
    notes: list[str] = []
    if mode == Mode.SPECIFIED:
        reference_fn = None
    else:
        reference_fn = reference_fn or default_reference_fn()
        if reference_fn is None:
            if mode == Mode.REFERENCE:
                raise InputError("mode 'reference' needs evbench.design.reference (not installed yet)", field="--mode")
            notes.append(
                "no reference model available (evbench.design.reference missing): x_sim is simulated on each "
                "vehicle as specified, so deviations measure real car vs its own simulation"
            )
    # simulate only what can be scored: criteria with real values for >= 2 vehicles, on the vehicles that
    # have one (a metric without a real value to compare with cannot enter eq. 3; saves e.g. the slalom runs)
    has_real = {c.name: {v.id for v in vehicles if real_value(v, c)[0] is not None} for c in definition.criteria}
    scorable = [c for c in definition.criteria if len(has_real[c.name]) >= 2]
    sims = [
        simulate(v, definition, reference_fn, settings, [c for c in scorable if v.id in has_real[c.name]])
        for v in vehicles
    ]
    result = score_fleet([_entry(sv, definition) for sv in sims], definition, weights, missing, min_coverage)
    result.notes = notes + result.notes
    if explain:
        from .explain import explain_fleet

        result.explanations = explain_fleet(sims, result, settings)
    return result
