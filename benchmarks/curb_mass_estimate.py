"""How good is the spec-sheet import's estimate of a missing curb mass, and would another regressor set do better?

The import (``params.estimate.fleet_statistics``) fits curb mass on the rows of the shipped sheet that give one;
a user's sheet is estimated with those shipped statistics. This script scores candidate regressor sets:

* leave-one-out on the shipped sheet (refit without the car, predict it);
* blind on the hold-out, unseen and edge sheets (fitted on the shipped sheet only, as the import does).

Each car is built with its curb and test mass blanked, so the inputs (gross energy from the net energy, a
missing height) are the import's estimates where the sheet has none. The adopted set's prediction is the
import's own (checked against the built vehicle). Run: ``python benchmarks/curb_mass_estimate.py``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from scipy import stats as sps

from evbench.core.units import J_PER_KWH
from evbench.data.registry import data_path
from evbench.params.estimate import fleet_statistics
from evbench.params.spec_rows import read_rows
from evbench.params.spec_sheet import vehicle_from_spec
from evbench.params.vehicle import Vehicle

ROOT = Path(__file__).resolve().parents[1]
BLIND_SHEETS = (
    "benchmarks/data/holdout_fleet.csv",
    "tests/data/unseen_fleet.csv",
    "tests/data/unseen_fleet_2.csv",
    "benchmarks/data/edge_fleet.csv",
    "benchmarks/data/edge_fleet_2.csv",
    "benchmarks/data/edge_fleet_3.csv",
    "benchmarks/data/edge_fleet_4.csv",
)


def _footprint(v: Vehicle) -> float:
    return v.dimensions.length_m * v.dimensions.width_m


def _volume(v: Vehicle) -> float:
    return v.dimensions.length_m * v.dimensions.width_m * v.dimensions.height_m


def _gross_kwh(v: Vehicle) -> float:
    return v.battery.gross_energy_j / J_PER_KWH


def _power_kw(v: Vehicle) -> float:
    return sum(u.peak_power_w for u in v.drive_units) / 1e3


def _awd(v: Vehicle) -> float:
    return float(len(v.drive_units) > 1)


FEATURES: dict[str, Callable[[Vehicle], float]] = {
    "footprint [m2]": _footprint,
    "volume LxWxH [m3]": _volume,
    "gross energy [kWh]": _gross_kwh,
    "machine power [kW]": _power_kw,
    "AWD (two machines)": _awd,
}
SETS: dict[str, tuple[str, ...]] = {
    "energy only": ("gross energy [kWh]",),
    "footprint, energy (before)": ("footprint [m2]", "gross energy [kWh]"),
    "volume, energy": ("volume LxWxH [m3]", "gross energy [kWh]"),
    "footprint, energy, power": ("footprint [m2]", "gross energy [kWh]", "machine power [kW]"),
    "footprint, energy, AWD": ("footprint [m2]", "gross energy [kWh]", "AWD (two machines)"),
    "volume, energy, AWD": ("volume LxWxH [m3]", "gross energy [kWh]", "AWD (two machines)"),
}
IMPORT_SET = "volume, energy"  # the set params.estimate.fleet_statistics fits (checked against the import)


def _blank(row: dict) -> dict:
    return {**row, "curb_mass_kg": "", "test_mass_kg": ""}


def _given(row: dict, key: str) -> float | None:
    try:
        f = float(row.get(key) or "")
    except ValueError:
        return None
    return f if math.isfinite(f) else None


def _fit_rows(rows: Sequence[dict]) -> list[tuple[dict, Vehicle]]:
    """The rows the import fits on (given curb mass, length, width, gross energy), with their vehicles."""
    keep = [r for r in rows if None not in (_given(r, k) for k in ("curb_mass_kg", "length_mm", "width_mm"))]
    keep = [r for r in keep if None not in (_given(r, "height_mm"), _given(r, "battery_gross_kwh"))]
    return [(r, vehicle_from_spec(r, "fit row")) for r in keep]


def ols(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """OLS with intercept: coefficients and their two-sided t-test p values."""
    a = np.column_stack([np.ones(len(y)), x])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    dof = len(y) - a.shape[1]
    s2 = float(np.sum((y - a @ coef) ** 2)) / dof
    se = np.sqrt(np.diag(s2 * np.linalg.inv(a.T @ a)))
    return coef, 2.0 * sps.t.sf(np.abs(coef / se), dof)


def _x(vehicles: Sequence[Vehicle], names: Sequence[str]) -> np.ndarray:
    return np.array([[FEATURES[n](v) for n in names] for v in vehicles])


def _predict(fit_rows: list[tuple[dict, Vehicle]], names: Sequence[str], v: Vehicle) -> float:
    y = np.array([float(r["curb_mass_kg"]) for r, _ in fit_rows])
    coef, _ = ols(_x([fv for _, fv in fit_rows], names), y)
    return float(coef[0] + coef[1:] @ _x([v], names)[0])


def _errors(pairs: list[tuple[float, float]]) -> tuple[float, float, float]:
    e = np.array([100.0 * (p / m - 1.0) for p, m in pairs])
    return float(np.mean(np.abs(e))), float(np.mean(e)), float(e[np.argmax(np.abs(e))])


def measure() -> dict:
    """``{set: {"loo": (mape, mean, worst), "blind": ..., "coef": ..., "p": ...}}`` and per-car predictions."""
    shipped = read_rows(data_path("fleet/specs.csv"))
    fit_all = _fit_rows(shipped)
    loo_cars = [r for r in shipped if _given(r, "curb_mass_kg") is not None]
    blind, seen = [], set()
    for sheet in BLIND_SHEETS:
        for r in read_rows(ROOT / sheet):
            key = (r.get("length_mm"), r.get("width_mm"), r.get("battery_gross_kwh"), r.get("drive"))
            if _given(r, "curb_mass_kg") is not None and key not in seen:  # a car on two sheets counted once
                seen.add(key)
                blind.append((sheet, r))
    stats_all = fleet_statistics(shipped)
    blind_v = [(s, r, vehicle_from_spec(_blank(r), s, stats_all)) for s, r in blind]
    out: dict = {"cars": {}}
    for name, feats in SETS.items():
        loo = []
        for r in loo_cars:
            rest = [fr for fr in fit_all if fr[0]["id"] != r["id"]]
            v = vehicle_from_spec(_blank(r), "loo", fleet_statistics([x for x in shipped if x["id"] != r["id"]]))
            p = _predict(rest, feats, v)
            if name == IMPORT_SET:
                assert abs(p - v.mass.curb_mass_kg) < 1e-6, (r["id"], p, v.mass.curb_mass_kg)
            loo.append((p, float(r["curb_mass_kg"])))
        bl = [(_predict(fit_all, feats, v), float(r["curb_mass_kg"])) for _, r, v in blind_v]
        y = np.array([float(r["curb_mass_kg"]) for r, _ in fit_all])
        coef, pv = ols(_x([fv for _, fv in fit_all], feats), y)
        missing = {
            r["id"]: _predict(fit_all, feats, vehicle_from_spec(r, "shipped", stats_all))
            for r in shipped
            if _given(r, "curb_mass_kg") is None
        }
        out[name] = {"loo": _errors(loo), "blind": _errors(bl), "coef": coef, "p": pv, "missing": missing}
        out["cars"][name] = [(s, r["id"], p, m) for (s, r, _), (p, m) in zip(blind_v, bl, strict=True)]
    out["n"] = (len(fit_all), len(loo_cars), len(blind))
    return out


def main() -> None:
    res = measure()
    n_fit, n_loo, n_blind = res["n"]
    print(f"fit rows {n_fit}; leave-one-out cars {n_loo}; blind cars {n_blind} (distinct, given curb mass)")
    print(
        f"{'regressors':30s} {'LOO MAPE':>8s} {'mean':>6s} {'worst':>6s} {'blind MAPE':>10s} {'mean':>6s} {'worst':>6s}"
    )
    for name in SETS:
        (la, lm, lw), (ba, bm, bw) = res[name]["loo"], res[name]["blind"]
        print(f"{name:30s} {la:8.1f} {lm:+6.1f} {lw:+6.1f} {ba:10.1f} {bm:+6.1f} {bw:+6.1f}")
    print("blind MAPE per sheet (distinct cars with a given curb mass):")
    for sheet in BLIND_SHEETS:
        cells = []
        for name in SETS:
            e = [abs(p / m - 1.0) * 100.0 for s, _, p, m in res["cars"][name] if s == sheet]
            cells.append(f"{np.mean(e):5.1f}")
        print(f"  {sheet:36s} n={len(e):2d}  " + " ".join(cells))
    for name, feats in SETS.items():
        c, p = res[name]["coef"], res[name]["p"]
        terms = ", ".join(f"{f} {ci:+.4g} (p={pi:.3f})" for f, ci, pi in zip(feats, c[1:], p[1:], strict=True))
        miss = ", ".join(f"{k} {v:.0f}" for k, v in res[name]["missing"].items())
        print(f"{name}: intercept {c[0]:+.0f} (p={p[0]:.3f}); {terms}\n    shipped cars without curb mass: {miss}")


if __name__ == "__main__":
    main()
