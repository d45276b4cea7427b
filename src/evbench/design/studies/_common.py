"""Shared helpers of the concept studies: variant construction and report writing."""

from __future__ import annotations

import json
import math
from pathlib import Path

from ...params.vehicle import Vehicle


def vary_mass_and_split(base: Vehicle, *, mass_factor: float = 1.0, front_frac: float | None = None) -> Vehicle:
    """``base`` with the test/curb mass scaled and/or the static front load fraction changed.

    Inertias follow physically (the chassis design does not choose them): yaw inertia scaled with m a b
    (dynamic index kept), roll/pitch inertia with the sprung mass; unsprung masses kept (assumption).
    """
    m0 = base.mass.test_mass_kg
    lam0 = base.mass.front_axle_load_frac
    lam = lam0 if front_frac is None else front_frac
    m = m0 * mass_factor
    ch = base.chassis
    mu = 2 * (ch.front.unsprung_mass_kg + ch.rear.unsprung_mass_kg)
    s_ratio = (m - mu) / (m0 - mu)
    yaw = ch.yaw_inertia_kgm2 * mass_factor * (lam * (1 - lam)) / (lam0 * (1 - lam0))
    changes = {
        "mass.test_mass_kg": m,
        "mass.curb_mass_kg": base.mass.curb_mass_kg * mass_factor,
        "mass.front_axle_load_frac": lam,
        "chassis.yaw_inertia_kgm2": yaw,
        "chassis.roll_inertia_kgm2": ch.roll_inertia_kgm2 * s_ratio,
        "chassis.pitch_inertia_kgm2": ch.pitch_inertia_kgm2 * s_ratio,
    }
    return base.with_changes(changes, note="concept study variant")


def with_chassis_of(vehicle: Vehicle, donor: Vehicle) -> Vehicle:
    """``vehicle`` with the suspension/kinematics of ``donor`` (non-adaptive) but its own inertias."""
    keep = vehicle.chassis
    ch = donor.chassis.model_copy(update={
        "yaw_inertia_kgm2": keep.yaw_inertia_kgm2,
        "roll_inertia_kgm2": keep.roll_inertia_kgm2,
        "pitch_inertia_kgm2": keep.pitch_inertia_kgm2,
        "front": donor.chassis.front.model_copy(update={"unsprung_mass_kg": keep.front.unsprung_mass_kg}),
        "rear": donor.chassis.rear.model_copy(update={"unsprung_mass_kg": keep.rear.unsprung_mass_kg}),
    })  # fmt: skip
    return vehicle.model_copy(update={"chassis": ch})


def default_targets():
    """Seed-000 targets; toe calibrated on the handling layer's double track when it is available (the model
    the studies evaluate on), else on the quasi-static model."""
    from ..chassis_adaption import DesignTargets, UndersteerModel

    try:
        from ...maneuvers.handling import RampSteer  # noqa: F401
    except ImportError:
        return DesignTargets()
    return DesignTargets(understeer_model=UndersteerModel.DOUBLE_TRACK)


def finite(d: dict) -> dict:
    """Drop non-finite floats (metrics never carry NaN)."""
    return {k: float(v) for k, v in d.items() if isinstance(v, int | float) and math.isfinite(v)}


def write_report(directory: str | Path, name: str, result) -> list[Path]:
    """Write ``<name>.png`` (result.plot()), ``<name>.csv`` (result.table()), ``<name>.json`` and
    ``<name>.md`` (verdict + table) into ``directory``; returns the written paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    fig, _ = result.plot()
    p = out / f"{name}.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)
    table = result.table()
    p = out / f"{name}.csv"
    table.to_csv(p, index=False)
    paths.append(p)
    p = out / f"{name}.json"
    p.write_text(json.dumps(result.to_json(), indent=2, allow_nan=False))
    paths.append(p)
    p = out / f"{name}.md"
    p.write_text(f"# {result.title}\n\n{result.verdict}\n\n{table.to_markdown(index=False) if _has_tabulate() else table.to_string(index=False)}\n\n![plot]({name}.png)\n")  # fmt: skip
    paths.append(p)
    return paths


def _has_tabulate() -> bool:
    try:
        import tabulate  # noqa: F401
    except ImportError:
        return False
    return True
