"""Provider ``cost``: ``powertrain_cost_eur`` and its breakdown (default cost model, EUR)."""

from __future__ import annotations

from ...design.cost import DEFAULT_COST_MODEL, CostModel, powertrain_cost
from ...params.vehicle import Vehicle
from ..context import EvaluationContext
from .base import ProviderSpec, metric_keys


def cost_metrics(
    vehicle: Vehicle,
    settings: object = None,
    model: CostModel | None = None,
    *,
    context: EvaluationContext | None = None,
) -> dict[str, float]:
    """Powertrain cost metrics of ``vehicle``, EUR (``settings`` and ``context`` unused; ``model``
    overrides the rates)."""
    c = powertrain_cost(vehicle, model or DEFAULT_COST_MODEL)
    return {
        "powertrain_cost_eur": c.total_eur,
        "cost_battery_eur": c.battery_eur,
        "cost_machines_eur": c.machines_eur,
        "cost_inverters_eur": c.inverters_eur,
        "cost_gearboxes_eur": c.gearboxes_eur,
    }


SPEC = ProviderSpec(
    "cost",
    metric_keys(
        ("powertrain_cost_eur", "EUR", "battery + machines + inverters + gearboxes"),
        ("cost_battery_eur", "EUR", "battery pack"),
        ("cost_machines_eur", "EUR", "electric machines"),
        ("cost_inverters_eur", "EUR", "inverters"),
        ("cost_gearboxes_eur", "EUR", "gearboxes"),
    ),
    cost_metrics,
)
