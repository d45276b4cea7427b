"""Running a benchmark (Rosenberger et al., §5): real values, simulation of each vehicle's reference
model through :func:`~evbench.evaluate.evaluation.evaluate`, scoring, explanations.

Each criterion compares the value simulated on the vehicle's state-of-the-art reference model (``x_sim``,
a metric of :func:`evbench.evaluate.evaluation.evaluate`) with the measured value of the real car
(``x_real``, a field of ``Vehicle.real``). Missing values are never faked: a criterion without a simulated
metric or a real value is either excluded for that vehicle with its weight renormalised
(``missing="exclude"``, the default) or scored at the fleet median of the adapted deviations
(``missing="median"``); both are reported per vehicle.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence

from ...core.errors import EvbenchError, InputError
from ...core.units import J_PER_KWH
from ...design.reference import reference_vehicle
from ...params.vehicle import Vehicle
from ..context import EvaluationContext
from ..evaluation import PROVIDERS, EvaluationSettings, evaluate
from .definition import BenchmarkDefinition, Criterion, MissingPolicy, Mode, load_definition
from .explain import explain_fleet
from .result import BenchmarkResult, SimulatedVehicle, VehicleScore
from .scoring import score_fleet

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
            raise InputError(
                f"unknown derived real value {name!r}; accepted: {', '.join(DERIVED_REAL)}",
                field=f"criteria.{criterion.name}.real",
            )
        return fn(vehicle)
    if criterion.real not in type(vehicle.real).model_fields:
        return None, f"no real value field real.{criterion.real} in the vehicle data"
    value = getattr(vehicle.real, criterion.real)
    if value is None:
        return None, f"no real value (real.{criterion.real})"
    return float(value), ""


# -------------------------------------------------------------------------------------- simulation


def _crash_reason(exc: Exception) -> str:
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"provider crashed: {type(exc).__name__}: {text}"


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
    needed metric is still missing). All providers share one evaluation context (one WLTC run)."""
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
    context = EvaluationContext.resolve(sim_vehicle, settings, None)
    sv = SimulatedVehicle(vehicle, sim_vehicle, mode, {}, {}, {}, context, notes)
    for name in order:
        if name not in hinted and needed <= set(sv.metrics):
            break  # also when nothing is needed: no provider runs
        try:
            ev = evaluate(sim_vehicle, settings.for_provider(name), context)
        except Exception as exc:  # a crashing provider must not take the whole benchmark down: report it
            sv.failures[name] = _crash_reason(exc)
            notes.append(f"provider '{name}' crashed on {vehicle.id} ({type(exc).__name__}); its metrics are missing")
            continue
        for k, v in ev.metrics.items():
            sv.metrics.setdefault(k, v)
            sv.key_provider.setdefault(k, name)
        sv.failures |= ev.failures
    return sv


def _why_no_sim(c: Criterion, sv: SimulatedVehicle) -> str:
    fails = [f"{k}: {m}" for k, m in sv.failures.items() if k.split(".")[0] == (c.provider or "")]
    if c.provider and c.provider not in PROVIDERS:
        return f"metric {c.metric} not produced by any registered provider (expected from '{c.provider}')"
    if fails:
        return f"simulation of {c.metric} failed ({'; '.join(fails)})"
    return f"metric {c.metric} not produced by any registered provider"


def _entry(sv: SimulatedVehicle, definition: BenchmarkDefinition) -> VehicleScore:
    """The unscored entry of one vehicle: simulated and real values per criterion, reasons if missing."""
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
            e.missing[c.name] = _why_no_sim(c, sv)
    return e


def _check_fleet(vehicles: list[Vehicle]) -> None:
    if len(vehicles) < 2:
        raise InputError(f"a benchmark needs at least 2 vehicles, got {len(vehicles)}", field="vehicles")
    ids = [v.id for v in vehicles]
    if len(set(ids)) != len(ids):
        raise InputError("vehicle ids must be unique in a benchmark", field="vehicles")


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
    """Benchmark a fleet (Rosenberger et al., §5): simulate each vehicle's reference model, compare with
    the real values, score, weight and rank; with ``explain`` add the parameter-swap explanations and the
    energy breakdowns per cycle (``result.explanations``).

    ``weights`` (weight key -> number, normalised) default to the definition's (Table 2); ``mode``
    ``reference`` (= ``auto``) simulates the reference model of :func:`evbench.design.reference.reference_vehicle`
    (or of ``reference_fn``), ``specified`` the vehicles as given. ``min_coverage``: see :func:`score_fleet`.
    """
    vehicles = list(vehicles)
    _check_fleet(vehicles)
    definition = definition or load_definition()
    try:
        mode = Mode(mode)
    except ValueError:
        raise InputError(f"mode {mode!r} not one of auto, reference, specified", field="--mode") from None
    reference_fn = None if mode == Mode.SPECIFIED else (reference_fn or reference_vehicle)
    # simulate only what can be scored: criteria with real values for >= 2 vehicles, on the vehicles that
    # have one (a metric without a real value to compare with cannot enter eq. 3; saves e.g. the slalom runs)
    has_real = {c.name: {v.id for v in vehicles if real_value(v, c)[0] is not None} for c in definition.criteria}
    scorable = [c for c in definition.criteria if len(has_real[c.name]) >= 2]
    sims = [
        simulate(v, definition, reference_fn, settings, [c for c in scorable if v.id in has_real[c.name]])
        for v in vehicles
    ]
    result = score_fleet([_entry(sv, definition) for sv in sims], definition, weights, missing, min_coverage)
    if explain:
        result.explanations = explain_fleet(sims, result, settings)
    return result
