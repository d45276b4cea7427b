"""The fourth edge audit sheet (benchmarks/data/edge_fleet_4.csv): four real cars none of the other sheets has
(a 1.27 t carbon-fibre city car on 155/70 R19 tyres, a rear-drive 3.9 m city car with 28.5 kWh usable, a
compact SUV with a 35.5 kWh pack and no published mass on the sheet, a 160 kW front-drive city car), every
value with its source page (edge_fleet_4_sources.csv), and the defects the audit found. Cheap tests only: the
sheet is read and checked, no cycle or manoeuvre is simulated."""

from __future__ import annotations

import pytest

from evbench.params.io import vehicle_fields
from evbench.params.spec_sheet import read_spec_sheet
from sourced_sheets import AUDIT_DATA, check_audit_sheet, rows

SHEET = AUDIT_DATA / "edge_fleet_4.csv"


@pytest.fixture(scope="module")
def fleet():
    return read_spec_sheet(SHEET)


def test_columns_cars_and_sources():
    ids = check_audit_sheet("edge_fleet_4")  # and none of them on another sheet of real cars
    assert ids == {"bmw_i3_2013", "honda_e_2020", "mazda_mx30_2020", "mini_cooper_se_2024"}


def test_the_sheet_loads_and_validates(fleet, evbench_cli):
    assert sorted(fleet) == sorted(r["id"] for r in rows(SHEET))
    i3 = fleet["bmw_i3_2013"]
    assert i3.tires.front.size == i3.tires.rear.size == "155/70 R19" and "tires.front" not in i3.estimated
    assert "mass.curb_mass_kg" in fleet["mazda_mx30_2020"].estimated  # no mass on the sheet: the regression's
    out = evbench_cli("vehicle", "validate", str(SHEET))
    assert out.returncode == 0 and out.stdout.strip() == f"{SHEET}: ok (4 vehicles)"


def _kind(vehicle, path: str) -> tuple[str, str]:
    (field,) = [f for f in vehicle_fields(vehicle) if f["si_path"] == path]
    return field["kind"], field["note"]


def test_defaults_a_row_cannot_set_are_shown_as_estimated(fleet):
    # `vehicle show` called the lift-off regeneration (1.0 m/s2, the deceleration the lane change coasts with),
    # the tyre family of a given size (summer) and the machine layout (central) "given", though no column of
    # the sheet holds them: every spec-sheet car got them as silent defaults
    i3 = fleet["bmw_i3_2013"]
    kind, note = _kind(i3, "brakes.liftoff_regen_decel_mps2")
    assert (kind, note) == ("estimated", "default 1.0 m/s2 lift-off regeneration (the sheet has no column for it)")
    assert _kind(i3, "tires.front.family") == (
        "estimated",
        "default summer family of the size (the sheet has no tyre-family column)",
    )
    assert _kind(i3, "drive_units.rear.layout")[0] == "estimated"
    assert _kind(i3, "tires.front.size") == ("given", "")  # the sizes themselves are the sheet's
    # an estimated size keeps the size estimate's note for the whole tyre (family included)
    kind, note = _kind(fleet["mazda_mx30_2020"], "tires.front.family")
    assert kind == "estimated" and note.startswith("default 215/55 R17 for test mass")


def test_handling_results_name_an_estimated_tyre_size_among_their_estimated_inputs(fleet):
    # the MX-30 row has no tyre size: the handling results ran on the default 215/55 R17 but their note
    # "estimated inputs (evbench vehicle show): ..." named only tires.rolling_resistance_coefficient
    from evbench.params.derived import estimated_inputs

    mx30 = estimated_inputs(fleet["mazda_mx30_2020"].estimated)
    assert {"tires.front", "tires.rear", "tires.rolling_resistance_coefficient"} <= set(mx30)
    i3 = estimated_inputs(fleet["bmw_i3_2013"].estimated)  # given sizes: only their family is estimated
    assert "tires.front" not in i3 and "tires.front.family" in i3
    assert not any(k.startswith(("brakes.", "battery.")) for k in i3)  # not inputs of the handling models


def test_the_lane_change_names_the_estimated_liftoff_regeneration_it_coasted_with(fleet):
    # the ISO 3888-2 driver releases the accelerator at the entry gate and the car slows by the vehicle's
    # lift-off regeneration, a default on every spec-sheet car; the result did not name it as estimated
    from types import SimpleNamespace

    from evbench.maneuvers.handling import DoubleLaneChange

    setup = SimpleNamespace(vehicle=fleet["honda_e_2020"])
    (note,) = DoubleLaneChange()._regen_note(setup, 1.0)
    assert note == (
        "estimated input brakes.liftoff_regen_decel_mps2 = 1 m/s2: default 1.0 m/s2 lift-off regeneration "
        "(the sheet has no column for it) (liftoff_regen_mps2 sets it)"
    )
    assert DoubleLaneChange(liftoff_regen_mps2=0.5)._regen_note(setup, 0.5) == []  # the test set it
    given = fleet["honda_e_2020"].model_copy(update={"estimated": {}})  # e.g. a vehicle file that gives it
    assert DoubleLaneChange()._regen_note(SimpleNamespace(vehicle=given), 1.0) == []


def test_design_names_the_estimated_inputs_it_started_from(evbench_cli):
    # the chassis design of the MX-30 (springs, dampers, anti-roll bars from the sprung mass, load split, CG
    # height and tracks) started from an estimated mass (1404 kg; CAR magazine gives 1645 kg), estimated CG
    # height, tracks and tyres, and neither its table nor its JSON named an estimated input
    import json

    out = evbench_cli("design", "mazda_mx30_2020", "--specs", str(SHEET), "--json")
    assert out.returncode == 0
    est = json.loads(out.stdout)["estimated"]
    assert {"mass.curb_mass_kg", "mass.cg_height_m", "dimensions.track_front_m", "tires.front"} <= set(est)
    out = evbench_cli("design", "mazda_mx30_2020", "--specs", str(SHEET))
    assert f"estimated inputs: mazda_mx30_2020 {len(est)} (evbench vehicle show ID lists them with how)" in out.stdout


def test_the_ride_table_names_how_many_inputs_were_estimated(evbench_cli):
    # `ride run` listed the estimated inputs under "estimated" in its JSON only; the table said nothing
    out = evbench_cli("ride", "run", "mazda_mx30_2020", "--specs", str(SHEET), "--duration", "3")
    assert out.returncode == 0
    assert "estimated inputs: mazda_mx30_2020 18 (evbench vehicle show ID lists them with how)" in out.stdout
