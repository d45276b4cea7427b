"""Component cost model of the electric powertrain (battery, machines, inverters, gearboxes), EUR.

Angerer et al. (2019, Sec. 1 and Fig. 1) names costs, consumption, performance and handling as
the holistic objectives of a powertrain design optimisation but gives no cost figures. The numbers below
are therefore **stated assumptions** of evbench, chosen to be of the order of public figures and meant
for *comparing* concepts, not for quoting prices:

* Battery pack: the BloombergNEF lithium-ion battery price survey reports volume-weighted pack prices of
  roughly 140 USD/kWh (2023) and 115 USD/kWh (2024), with LFP packs cheaper than NMC by about a
  fifth. Assumption: NMC 120, NCA 125, LFP 95 EUR/kWh gross pack energy, a small factor for the cell
  format (pack integration effort), plus a fixed 600 EUR for housing, BMS and HV connectors.
* Machines: cost = fixed + EUR/kW x peak power + EUR/Nm x peak torque, by type. Torque drives active
  material (copper, laminations, magnets for PMSM), power the speed/cooling effort. Orders of magnitude
  from the US DRIVE Electrical and Electronics Technical Team roadmap targets (traction drive system
  around 6-8 USD/kW at 100 kW, high volume) raised to today's typical supplier level. Assumption.
* Inverters: fixed + EUR/kVA of apparent power S = P / (eta_inv x cos(phi)), cos(phi) = 0.9.
* Single-speed gearbox with differential: fixed + EUR per kN m of wheel torque (torque x ratio).
* In-wheel drive: two machines per axle, no gearbox or differential, and a premium factor on machine
  cost (sealing, unsprung-mass-optimised design, small volumes). Assumption: 1.3.

Every value can be overridden from a study YAML (``cost:`` section, same field names) or in Python with
``CostModel(**changes)``; see ``docs/studies.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import Field, ValidationError

from ..core.units import J_PER_KWH
from ..params.base import Frozen, NonNegativeFloat, PositiveFloat, validation_error_to_input_error
from ..params.vehicle import DriveLayout, Vehicle

COS_PHI = 0.9  # inverter apparent power S = P / (eta cos phi); assumption for PM/IM drives


class MachineCost(Frozen):
    """Cost of one electric machine: fixed + EUR/kW x peak power + EUR/Nm x peak torque."""

    fixed_eur: NonNegativeFloat
    eur_per_kw: NonNegativeFloat
    eur_per_nm: NonNegativeFloat


def _machines() -> dict[str, MachineCost]:
    return {
        "PMSM": MachineCost(fixed_eur=150.0, eur_per_kw=3.0, eur_per_nm=0.9),  # magnets scale with torque
        "IM": MachineCost(fixed_eur=150.0, eur_per_kw=3.0, eur_per_nm=0.5),  # copper cage, no magnets
        "EESM": MachineCost(fixed_eur=200.0, eur_per_kw=3.0, eur_per_nm=0.6),  # + rotor field supply
    }


class CostModel(Frozen):
    """All cost rates of the powertrain cost model (EUR); defaults are the documented assumptions."""

    battery_eur_per_kwh: dict[str, PositiveFloat] = Field(
        default_factory=lambda: {"NMC": 120.0, "NCA": 125.0, "LFP": 95.0},
        description="pack cost per kWh gross energy by cell chemistry",
    )
    cell_format_factor: dict[str, PositiveFloat] = Field(
        default_factory=lambda: {"cylindrical": 1.0, "prismatic": 0.97, "pouch": 1.03},
        description="pack integration effort by cell format (multiplies the EUR/kWh)",
    )
    battery_fixed_eur: NonNegativeFloat = 600.0
    machine: dict[str, MachineCost] = Field(default_factory=_machines)
    inverter_fixed_eur: NonNegativeFloat = 100.0
    inverter_eur_per_kva: NonNegativeFloat = 3.0
    gearbox_fixed_eur: NonNegativeFloat = 250.0
    gearbox_eur_per_knm_wheel: NonNegativeFloat = 25.0
    in_wheel_premium: PositiveFloat = 1.3

    def with_overrides(self, overrides: dict) -> CostModel:
        """Copy with (partial, nested) overrides from YAML, e.g. ``{"battery_eur_per_kwh": {"LFP": 80}}``."""
        data = self.model_dump()
        for key, value in overrides.items():
            if isinstance(value, dict) and isinstance(data.get(key), dict):
                merged = dict(data[key])
                for k, v in value.items():
                    merged[k] = {**merged[k], **v} if isinstance(v, dict) and isinstance(merged.get(k), dict) else v
                data[key] = merged
            else:
                data[key] = value
        try:
            return CostModel.model_validate(data)
        except ValidationError as exc:
            raise validation_error_to_input_error(exc, "cost overrides") from None


DEFAULT_COST_MODEL = CostModel()


@dataclass(frozen=True)
class CostBreakdown:
    """Powertrain cost by component, EUR."""

    battery_eur: float
    machines_eur: float
    inverters_eur: float
    gearboxes_eur: float

    @property
    def total_eur(self) -> float:
        """Sum of all components, EUR."""
        return self.battery_eur + self.machines_eur + self.inverters_eur + self.gearboxes_eur


def powertrain_cost(vehicle: Vehicle, model: CostModel = DEFAULT_COST_MODEL) -> CostBreakdown:
    """Cost of battery, machines, inverters and gearboxes of ``vehicle`` under ``model``, EUR.

    Drive-unit power and torque are axle totals; for in-wheel units they are shared by two machines
    (each priced with half the power and torque, plus the fixed cost, times ``in_wheel_premium``).
    """
    from ..core.errors import InputError

    b = vehicle.battery
    chem, fmt = b.chemistry.value, b.cell_format.value
    if chem not in model.battery_eur_per_kwh:
        raise InputError(f"no battery cost for chemistry {chem}", field="cost.battery_eur_per_kwh")
    if fmt not in model.cell_format_factor:
        raise InputError(f"no cell-format factor for {fmt}", field="cost.cell_format_factor")
    battery = (
        model.battery_fixed_eur
        + b.gross_energy_j / J_PER_KWH * model.battery_eur_per_kwh[chem] * (model.cell_format_factor[fmt])
    )
    machines = inverters = gearboxes = 0.0
    for du in vehicle.drive_units:
        mtype = du.motor_type.value
        if mtype not in model.machine:
            raise InputError(f"no machine cost for type {mtype}", field="cost.machine")
        mc = model.machine[mtype]
        n = du.n_machines
        p_kw, t_nm = du.peak_power_w / 1e3 / n, du.peak_torque_nm / n
        one = mc.fixed_eur + mc.eur_per_kw * p_kw + mc.eur_per_nm * t_nm
        premium = model.in_wheel_premium if du.layout == DriveLayout.IN_WHEEL else 1.0
        machines += n * one * premium
        s_kva = p_kw / (du.inverter_efficiency * COS_PHI)
        inverters += n * (model.inverter_fixed_eur + model.inverter_eur_per_kva * s_kva)
        if du.layout == DriveLayout.CENTRAL:
            wheel_knm = du.peak_torque_nm * du.gear_ratio / 1e3
            gearboxes += model.gearbox_fixed_eur + model.gearbox_eur_per_knm_wheel * wheel_knm
    return CostBreakdown(battery, machines, inverters, gearboxes)
