"""Metric provider ``cost``: ``powertrain_cost_eur`` and its breakdown (default cost model, EUR)."""

from __future__ import annotations

from ..params.vehicle import Vehicle
from .cost import DEFAULT_COST_MODEL, CostModel, powertrain_cost


def cost_metrics(vehicle: Vehicle, settings: object = None, model: CostModel | None = None) -> dict[str, float]:
    """Powertrain cost metrics of ``vehicle``, EUR (``settings`` unused; ``model`` overrides the rates)."""
    c = powertrain_cost(vehicle, model or DEFAULT_COST_MODEL)
    return {
        "powertrain_cost_eur": c.total_eur,
        "cost_battery_eur": c.battery_eur,
        "cost_machines_eur": c.machines_eur,
        "cost_inverters_eur": c.inverters_eur,
        "cost_gearboxes_eur": c.gearboxes_eur,
    }
