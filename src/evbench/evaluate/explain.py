"""Explanations of benchmark deviations ("reasoning for weaknesses", seed 004 abstract and §5.5).

1. **Parameter swaps**: for each vehicle and criterion, every parameter group that differs between the
   real car and its reference model is swapped one at a time (reference model with the real car's value)
   and only the provider that computes the criterion's metric is re-run. The contribution of a group is
   ``(x_ref - x_swapped) / x_real · 100`` in deviation points (same sign as eq. 3): the part of the
   deviation that is due to the reference model having a different value. What the swaps do not explain
   (interactions, and everything the real car does differently from the model) is the ``residual``.
2. **Energy breakdown**: for each cycle (WLTP, Ecotest), where the battery energy of the simulated model
   went (aero, rolling, grade, friction braking, machine, inverter, gearbox, battery, auxiliaries) from
   ``DriveResult.energy_breakdown_kwh``, per 100 km.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..core.errors import EvbenchError
from ..params.vehicle import Vehicle
from .evaluation import EvaluationSettings, evaluate

# named parameter groups swapped together: (group label, predicate on the dotted leaf path)
SWAP_GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("mass", ("mass.curb_mass_kg", "mass.test_mass_kg")),
    ("axle load / CG", ("mass.front_axle_load_frac", "mass.cg_height_m")),
    ("drag area CdA", ("aero.",)),
    ("rolling resistance", ("tires.rolling_resistance_coefficient",)),
    ("tyre size", ("tires.front.", "tires.rear.")),
    ("drivetrain efficiency", ("*.gearbox_efficiency", "*.inverter_efficiency")),
    ("machine torque", ("*.peak_torque_nm",)),
    ("machine power", ("*.peak_power_w",)),
    ("machine speed", ("*.max_speed_radps",)),
    ("gear ratio", ("*.gear_ratio",)),
    ("machine type / layout", ("*.motor_type", "*.layout", "*.rotor_inertia_kgm2")),
    ("battery capacity", ("battery.gross_energy_j", "battery.net_energy_j")),
    ("battery efficiency", ("battery.efficiency",)),
    ("battery configuration", ("battery.",)),
    ("auxiliary power", ("auxiliaries.",)),
    ("DC charging power", ("charging.dc_",)),
    ("AC charging efficiency", ("charging.ac_charging_efficiency",)),
    ("regenerative braking", ("brakes.",)),
    ("top speed limit", ("max_speed_mps",)),
    ("dimensions", ("dimensions.",)),
    ("chassis", ("chassis.",)),
)
NOT_SWAPPED = ("id", "name", "model_year", "body_type", "real", "estimated", "source")
ENERGY_COMPONENTS = (
    "aero", "rolling", "grade", "friction_brake", "machine_loss", "inverter_loss", "gearbox_loss",
    "battery_loss", "auxiliaries",
)  # fmt: skip
ENERGY_LABELS = {
    "aero": "aerodynamic drag", "rolling": "rolling resistance", "grade": "grade", "friction_brake": "friction braking",
    "machine_loss": "machine losses", "inverter_loss": "inverter losses", "gearbox_loss": "gearbox losses",
    "battery_loss": "battery losses", "auxiliaries": "auxiliaries",
}  # fmt: skip
MAX_CONTRIBUTIONS = 8  # rows kept per criterion (ranked by magnitude)


@dataclass(frozen=True)
class Swap:
    """One parameter group to swap: label, the dotted paths and their values in the reference / real car."""

    group: str
    changes: dict[str, object]  # path -> real car's value (what with_changes gets)
    reference: dict[str, object]  # path -> reference model's value (for display)
    real: dict[str, object]  # path -> real car's value (for display)


def _flatten(data, prefix: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    if isinstance(data, dict):
        for k, v in data.items():
            out |= _flatten(v, f"{prefix}{k}.")
    elif isinstance(data, list | tuple):
        for i, v in enumerate(data):
            out |= _flatten(v, f"{prefix}{i}.")
    else:
        out[prefix[:-1]] = data
    return out


def _matches(path: str, pattern: str) -> bool:
    if pattern.startswith("*."):  # any drive unit: drive_units.<i>.<field>
        return path.startswith("drive_units.") and path.endswith(pattern[1:])
    return path.startswith(pattern) if pattern.endswith(".") else path == pattern


def _group_of(path: str) -> str:
    for label, patterns in SWAP_GROUPS:
        if any(_matches(path, p) for p in patterns):
            return label
    return path


def parameter_swaps(real_vehicle: Vehicle, reference: Vehicle) -> list[Swap]:
    """Parameter groups that differ between the real car and its reference model (relative difference
    above 1e-9 for numbers). Drive units of a different topology are swapped as a whole."""
    a = reference.model_dump(mode="python")
    b = real_vehicle.model_dump(mode="python")
    for key in NOT_SWAPPED:
        a.pop(key, None)
        b.pop(key, None)
    swaps: dict[str, Swap] = {}
    if len(a["drive_units"]) != len(b["drive_units"]) or [d["axle"] for d in a["drive_units"]] != [
        d["axle"] for d in b["drive_units"]
    ]:

        def topo(units) -> str:
            return "; ".join(f"{d['axle']} {d['motor_type']} {d['layout']}" for d in units)

        swaps["drive units (topology)"] = Swap(
            "drive units (topology)", {"drive_units": [dict(d) for d in b["drive_units"]]},
            {"drive_units": topo(a["drive_units"])}, {"drive_units": topo(b["drive_units"])},
        )  # fmt: skip
        a.pop("drive_units")
        b.pop("drive_units")
    fa, fb = _flatten(a), _flatten(b)
    for path, va in fa.items():
        vb = fb.get(path, va)
        same = va == vb
        if isinstance(va, float) and isinstance(vb, float):
            same = abs(va - vb) <= 1e-9 * max(abs(va), abs(vb), 1e-30)
        if same:
            continue
        g = _group_of(path)
        s = swaps.setdefault(g, Swap(g, {}, {}, {}))
        s.changes[path] = vb
        s.reference[path] = va
        s.real[path] = vb
    return list(swaps.values())


def _fmt(value: object) -> object:
    if isinstance(value, float):
        return float(f"{value:.6g}")
    return value if isinstance(value, int | str | bool) or value is None else str(value)


def explain_vehicle(sim, entry, definition, settings: EvaluationSettings | None = None) -> dict:
    """Explanation of one vehicle: ranked parameter-swap contributions per criterion with real and
    simulated values, and the energy breakdowns per cycle. ``sim`` is a
    :class:`~evbench.evaluate.benchmark.SimulatedVehicle`, ``entry`` its scored ``VehicleScore``."""
    from .benchmark import provider_settings

    settings = settings or EvaluationSettings()
    out: dict = {"mode": sim.mode, "criteria": {}, "swaps": [], "notes": []}
    explained = [c for c in definition.criteria if c.name in entry.deviations_pct]
    swaps = parameter_swaps(sim.real_vehicle, sim.sim_vehicle) if sim.mode == "reference" else []
    if sim.mode != "reference":
        out["status"] = "no reference model: the simulated vehicle is the real car as specified, nothing to swap"
    elif not swaps:
        out["status"] = "reference model has the same parameters as the real car"
    else:
        out["status"] = "ok"
    providers = sorted({sim.key_provider[c.metric] for c in explained if c.metric in sim.key_provider})
    swapped_metrics: list[tuple[Swap, dict[str, float] | None, str]] = []
    for sw in swaps:
        try:
            veh = sim.sim_vehicle.with_changes(sw.changes)
        except (EvbenchError, ValueError) as exc:
            msg = str(exc).splitlines()[0]
            swapped_metrics.append((sw, None, f"swap not valid on its own: {msg}"))
            continue
        values: dict[str, float] = {}
        fails: list[str] = []
        for p in providers:
            ev = evaluate(veh, provider_settings(settings, p))
            values |= ev.metrics
            fails += [f"{k}: {m}" for k, m in ev.failures.items()]
        swapped_metrics.append((sw, values, "; ".join(fails)))
    out["swaps"] = [
        {"parameter": sw.group, "reference": {k: _fmt(v) for k, v in sw.reference.items()},
         "real": {k: _fmt(v) for k, v in sw.real.items()}, "status": msg or "ok"}
        for sw, _, msg in swapped_metrics
    ]  # fmt: skip
    for c in explained:
        x_ref, x_real = entry.sim[c.name], entry.real[c.name]
        rows = []
        for sw, values, _msg in swapped_metrics:
            if values is None or c.metric not in values:
                continue
            contribution = (x_ref - values[c.metric]) / x_real * 100.0
            if abs(contribution) < 1e-6:
                continue
            rows.append({"parameter": sw.group, "contribution_pct": contribution, "value_swapped": values[c.metric]})
        rows.sort(key=lambda r: -abs(r["contribution_pct"]))
        explained_sum = sum(r["contribution_pct"] for r in rows)
        out["criteria"][c.name] = {
            "deviation_pct": entry.deviations_pct[c.name],
            "simulated": x_ref,
            "real": x_real,
            "unit": c.unit,
            "provider": sim.key_provider.get(c.metric),
            "contributions": rows[:MAX_CONTRIBUTIONS],
            "residual_pct": entry.deviations_pct[c.name] - explained_sum,
        }
    try:
        out["energy_breakdown_kwh_100km"] = energy_breakdowns(sim.sim_vehicle)
    except EvbenchError as exc:
        out["energy_breakdown_kwh_100km"] = {}
        out["notes"].append(f"energy breakdown failed: {exc}")
    return out


def energy_breakdowns(vehicle: Vehicle, cycles: Sequence[str] | None = None) -> dict[str, dict[str, float]]:
    """Energy breakdown per cycle, kWh/100 km: road loads (aero, rolling, grade), friction braking and
    the losses of machine, inverter, gearbox and battery plus auxiliaries; ``battery_net`` is the net
    battery energy per 100 km for comparison (the sum differs by regenerated energy and kinetic energy)."""
    from ..maneuvers.drive import drive
    from ..maneuvers.longitudinal_metrics import ECOTEST_CYCLE, WLTP_CYCLE

    cycles = list(cycles) if cycles is not None else [WLTP_CYCLE, ECOTEST_CYCLE]
    out: dict[str, dict[str, float]] = {}
    for cyc in cycles:
        res = drive(vehicle, cyc)
        per100 = 100.0 / res.distance_km if res.distance_km > 0 else 0.0
        eb = res.energy_breakdown_kwh
        row = {k: eb.get(k, 0.0) * per100 for k in ENERGY_COMPONENTS}
        row["battery_net"] = eb.get("battery_net", 0.0) * per100
        out[cyc] = row
    return out


def explain_fleet(sims: Sequence, result, settings: EvaluationSettings | None = None) -> dict[str, dict]:
    """Explanations of every vehicle of a :class:`~evbench.evaluate.benchmark.BenchmarkResult`, by id."""
    return {sv.real_vehicle.id: explain_vehicle(sv, result.vehicle(sv.real_vehicle.id), result.definition, settings)
            for sv in sims}  # fmt: skip
