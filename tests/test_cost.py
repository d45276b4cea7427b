"""Powertrain cost model: component closed forms, overrides, provider key."""

import pytest

import evbench
from evbench.core.errors import InputError
from evbench.core.units import J_PER_KWH
from evbench.design.cost import COS_PHI, DEFAULT_COST_MODEL, CostModel, powertrain_cost
from evbench.evaluate.evaluation import EvaluationSettings, evaluate
from evbench.evaluate.providers.cost import cost_metrics
from evbench.studies.derive import derive_vehicle


@pytest.fixture(scope="module")
def id3():
    return evbench.load_vehicle("vw_id3_properf_2020")


def test_components_match_closed_form(id3):
    m = DEFAULT_COST_MODEL
    c = powertrain_cost(id3, m)
    b = id3.battery
    assert c.battery_eur == pytest.approx(
        m.battery_fixed_eur
        + b.gross_energy_j / J_PER_KWH * m.battery_eur_per_kwh["NMC"] * m.cell_format_factor["pouch"]
    )
    du = id3.drive_units[0]
    mc = m.machine["PMSM"]
    assert c.machines_eur == pytest.approx(mc.fixed_eur + mc.eur_per_kw * 150.0 + mc.eur_per_nm * 310.0)
    s_kva = 150.0 / (du.inverter_efficiency * COS_PHI)
    assert c.inverters_eur == pytest.approx(m.inverter_fixed_eur + m.inverter_eur_per_kva * s_kva)
    assert c.gearboxes_eur == pytest.approx(m.gearbox_fixed_eur + m.gearbox_eur_per_knm_wheel * 310 * 13 / 1e3)
    assert c.total_eur == pytest.approx(c.battery_eur + c.machines_eur + c.inverters_eur + c.gearboxes_eur)


def test_provider_key_and_breakdown(id3):
    out = cost_metrics(id3, None)
    assert set(out) >= {"powertrain_cost_eur", "cost_battery_eur", "cost_machines_eur"}
    assert out["powertrain_cost_eur"] == pytest.approx(powertrain_cost(id3).total_eur)
    ev = evaluate(id3, EvaluationSettings(providers=("cost",)))
    assert ev.metrics["powertrain_cost_eur"] == pytest.approx(out["powertrain_cost_eur"])


def test_overrides_are_partial_and_validated(id3):
    m = DEFAULT_COST_MODEL.with_overrides(
        {"battery_eur_per_kwh": {"NMC": 60.0}, "machine": {"PMSM": {"eur_per_nm": 0.0}}}
    )
    assert m.battery_eur_per_kwh["LFP"] == DEFAULT_COST_MODEL.battery_eur_per_kwh["LFP"]
    assert m.machine["PMSM"].eur_per_kw == DEFAULT_COST_MODEL.machine["PMSM"].eur_per_kw
    assert powertrain_cost(id3, m).battery_eur < powertrain_cost(id3).battery_eur
    with pytest.raises(InputError, match="battery_fixed_eur"):
        DEFAULT_COST_MODEL.with_overrides({"battery_fixed_eur": -5})
    with pytest.raises(InputError, match="turbo"):
        DEFAULT_COST_MODEL.with_overrides({"turbo_eur": 5})
    with pytest.raises(InputError):
        powertrain_cost(id3, CostModel(battery_eur_per_kwh={"LFP": 90.0}))


def test_cost_grows_with_battery_and_in_wheel_has_no_gearbox(id3):
    small = powertrain_cost(derive_vehicle(id3, {"battery_net_kwh": 45.0}))
    big = powertrain_cost(derive_vehicle(id3, {"battery_net_kwh": 77.0}))
    assert big.battery_eur > small.battery_eur
    iw = powertrain_cost(derive_vehicle(id3, {"topology": "in_wheel_RWD"}))
    assert iw.gearboxes_eur == 0.0
    # two machines with the in-wheel premium cost more than one central machine of the same wheel torque
    assert iw.machines_eur > powertrain_cost(id3).machines_eur
