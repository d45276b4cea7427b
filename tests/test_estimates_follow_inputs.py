"""Estimated values follow the inputs they were estimated from.

For every built-in sheet car and every editable input some estimate depends on, ``Vehicle.with_changes``
of that input must give the vehicle the import gives when the same value is on the sheet row: every
estimated value (and its note) the same, every given value kept. ``real`` (published comparison values,
never model inputs; the import copies the top speed cell there) is left out of the comparison.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache
from pathlib import Path

import pytest

from evbench.core.errors import InputError
from evbench.core.units import J_PER_KWH, KMH_PER_MPS, RPM_PER_RADPS
from evbench.data.registry import data_path
from evbench.params.derived import note_of
from evbench.params.estimate import MOTOR_MAX_SPEED_RANGE_RPM
from evbench.params.facts import with_published_facts
from evbench.params.io import BUILTIN_SHEET_LABEL, builtin_vehicles
from evbench.params.spec_rows import read_rows
from evbench.params.spec_sheet import read_spec_sheet, vehicle_from_spec
from evbench.params.vehicle import Vehicle


@cache
def _rows() -> dict[str, tuple[int, dict]]:
    return {str(r["id"]).strip(): (i, r) for i, r in enumerate(read_rows(data_path("fleet/specs.csv")), start=2)}


def _imported(vid: str, cells: dict[str, object]) -> Vehicle:
    """The built-in car ``vid`` as the import builds it with ``cells`` written into its sheet row."""
    i, row = _rows()[vid]
    row = {**row, **{k: ("" if v is None else v) for k, v in cells.items()}}
    return with_published_facts(vehicle_from_spec(row, f"{BUILTIN_SHEET_LABEL} row {i} ({vid})"), row)


def _leaves(obj, prefix=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _leaves(v, f"{prefix}{k}.")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _leaves(v, f"{prefix}{i}.")
    else:
        yield prefix[:-1], obj


def _differences(edited: Vehicle, imported: Vehicle, skip: tuple[str, ...] = ()) -> list[str]:
    """Leaves (values and estimate notes) in which ``edited`` differs from ``imported``."""
    a, b = (dict(_leaves(v.model_dump(mode="json", exclude={"real", "source"}))) for v in (edited, imported))
    out = []
    for path in sorted(a.keys() | b.keys()):
        if path.startswith(skip) or (path.startswith("estimated.") and path[len("estimated.") :].startswith(skip)):
            continue
        x, y = a.get(path, "<absent>"), b.get(path, "<absent>")
        same = x == y or (
            isinstance(x, float) and isinstance(y, float) and math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-15)
        )
        if not same:
            out.append(f"{path}: with_changes {x!r} != import {y!r}")
    return out


def _unit(v: Vehicle, ax: str):
    return v.drive_unit(ax)  # type: ignore[arg-type]


# input: (sheet cells, with_changes paths) of a realistic new value for car ``v``, or None where it does not apply
Edit = Callable[[Vehicle], tuple[dict[str, object], dict[str, object]] | None]


def _tyre(v: Vehicle) -> tuple[dict, dict]:
    new = "245/40 R20" if v.tires.rear.size != "245/40 R20" else "225/55 R18"
    return {"tire_front": new, "tire_rear": new}, {"tires.front.size": new, "tires.rear.size": new}


def _rear_tyre(v: Vehicle) -> tuple[dict, dict]:
    """The rear size alone: an estimated front size then follows as the import's "same as rear"."""
    new = "275/35 R21" if v.tires.rear.size != "275/35 R21" else "255/40 R20"
    return {"tire_rear": new}, {"tires.rear.size": new}


def _per_axle(column: str, path: str, factor: float) -> list[tuple[str, Edit]]:
    def make(ax: str) -> Edit:
        def edit(v: Vehicle):
            du = _unit(v, ax)
            if du is None:
                return None
            si = getattr(du, path) * factor
            cell = si * 1e-3 if path == "peak_power_w" else si
            return {column.format(ax=ax): cell}, {
                f"drive_units.{ax}.{path}": cell * 1e3 if path == "peak_power_w" else si
            }

        return edit

    return [(f"{column.format(ax=ax)}", make(ax)) for ax in ("front", "rear")]


def _mm(column: str, path: str, delta_mm: float) -> tuple[str, Edit]:
    def edit(v: Vehicle):
        section, key = path.split(".")
        new_mm = round(getattr(getattr(v, section), key) * 1e3 + delta_mm)
        return {column: new_mm}, {path: new_mm * 1e-3}

    return column, edit


def _energy(column: str, path: str, factor: float) -> tuple[str, Edit]:
    def edit(v: Vehicle):
        if path in v.estimated:
            return None  # the other energy is the car's input
        kwh = round(getattr(v.battery, path.split(".")[1]) / J_PER_KWH * factor, 1)
        return {column: kwh}, {path: kwh * J_PER_KWH}

    return column, edit


def _plain(column: str, path: str, new: Callable[[Vehicle], object], to_si=lambda x: x) -> tuple[str, Edit]:
    return column, lambda v: ({column: new(v)}, {path: to_si(new(v))})


def _voltage(v: Vehicle):
    if "battery.cells_series" not in v.estimated:
        return None  # given cells in series: the voltage is tied to them
    return {"pack_nominal_voltage_v": 400.0}, {"battery.nominal_voltage_v": 400.0}


def _dc_max(v: Vehicle):
    if v.charging.dc_max_power_w is None:
        return None  # no DC inlet: its mean power is 'none' too, a DC inlet needs both (with_changes refuses one)
    return {"dc_charge_max_kw": 250.0}, {"charging.dc_max_power_w": 250e3}


def _dc_mean(v: Vehicle):
    if v.charging.dc_max_power_w is None:
        return None
    kw = round(0.8 * v.charging.dc_max_power_w * 1e-3)
    return {"dc_charge_mean_kw": kw}, {"charging.dc_mean_power_w": kw * 1e3}


def _motor_type(ax: str) -> Edit:
    def edit(v: Vehicle):
        if _unit(v, ax) is None:
            return None
        new = "IM" if _unit(v, ax).motor_type.value != "IM" else "PMSM"
        return {f"motor_{ax}_type": new}, {f"drive_units.{ax}.motor_type": new}

    return edit


EDITS: list[tuple[str, Edit]] = [
    ("tyre size", _tyre),
    ("rear tyre size", _rear_tyre),
    _plain("curb_mass_kg", "mass.curb_mass_kg", lambda v: round(v.mass.curb_mass_kg + 150.0)),
    _plain("test_mass_kg", "mass.test_mass_kg", lambda v: round(v.mass.curb_mass_kg + 200.0)),
    _plain("front_axle_load_fraction", "mass.front_axle_load_frac", lambda v: 0.53),
    _energy("battery_gross_kwh", "battery.gross_energy_j", 1.2),
    _energy("battery_net_kwh", "battery.net_energy_j", 0.9),
    *_per_axle("motor_{ax}_power_kw", "peak_power_w", 1.25),
    *_per_axle("motor_{ax}_torque_nm", "peak_torque_nm", 1.15),
    *_per_axle("gear_ratio_{ax}", "gear_ratio", 1.1),
    _plain(
        "top_speed_kmh",
        "max_speed_mps",
        lambda v: round(v.max_speed_mps * KMH_PER_MPS + 20.0),
        lambda k: k / KMH_PER_MPS,
    ),
    _mm("wheelbase_mm", "dimensions.wheelbase_m", 100.0),
    _mm("length_mm", "dimensions.length_m", 150.0),
    _mm("width_mm", "dimensions.width_m", 40.0),
    _mm("height_mm", "dimensions.height_m", 60.0),
    _mm("track_front_mm", "dimensions.track_front_m", 30.0),
    _plain("drag_coefficient", "aero.drag_coefficient", lambda v: round(v.aero.drag_coefficient + 0.03, 3)),
    _plain("frontal_area_m2", "aero.frontal_area_m2", lambda v: round(v.aero.frontal_area_m2 + 0.15, 2)),
    _plain("rolling_resistance_coefficient", "tires.rolling_resistance_coefficient", lambda v: 0.0095),
    ("pack_nominal_voltage_v", _voltage),
    ("dc_charge_max_kw", _dc_max),
    ("dc_charge_mean_kw", _dc_mean),
    _plain("body", "body_type", lambda v: "suv" if v.body_type.value != "suv" else "hatchback"),
    _plain("cell_chemistry", "battery.chemistry", lambda v: "LFP" if v.battery.chemistry.value != "LFP" else "NMC"),
    _plain(
        "cell_format",
        "battery.cell_format",
        lambda v: "prismatic" if v.battery.cell_format.value != "prismatic" else "pouch",
    ),
    *[(f"motor_{ax}_type", _motor_type(ax)) for ax in ("front", "rear")],
    _mm("track_rear_mm", "dimensions.track_rear_m", -20.0),
    _mm("ground_clearance_mm", "dimensions.ground_clearance_m", 20.0),
    _plain("auxiliary_power_kw", "auxiliaries.power_w", lambda v: 0.45, lambda k: k * 1e3),
]
IDS = list(_rows())


def test_the_import_reproduces_the_builtin_fleet():
    """The reference of the tests below: the import path rebuilds each built-in car exactly."""
    fleet = builtin_vehicles()
    for vid in IDS:
        assert _differences(fleet[vid], _imported(vid, {})) == [], vid


def _cases(edit: Edit):
    """``(id, car, sheet cells, with_changes paths)`` of every car the edit applies to."""
    out = []
    for vid in IDS:
        v = builtin_vehicles()[vid]
        found = edit(v)
        if found is not None:
            out.append((vid, v, *found))
    assert out
    return out


@pytest.mark.parametrize("name,edit", EDITS, ids=[n for n, _ in EDITS])
def test_with_changes_follows_like_the_import(name: str, edit: Edit):
    """``with_changes(x=new)`` (full re-derivation) equals the import with x=new, on every car."""
    failures = []
    for vid, v, cells, changes in _cases(edit):
        diffs = _differences(v.with_changes(changes, rederive=True), _imported(vid, cells))
        failures += [f"{vid}: {d}" for d in diffs]
    assert failures == [], "\n".join(failures[:40])


@pytest.mark.parametrize("name,edit", EDITS, ids=[n for n, _ in EDITS])
def test_default_with_changes_follows_except_the_chassis(name: str, edit: Edit):
    """The default re-derivation is the same but for the simple chassis estimate (only with rederive=True)."""
    failures = []
    for vid, v, cells, changes in _cases(edit):
        diffs = _differences(v.with_changes(changes), _imported(vid, cells), skip=("chassis",))
        failures += [f"{vid}: {d}" for d in diffs]
    assert failures == [], "\n".join(failures[:40])


def test_a_study_sweep_over_tyre_size_follows():
    """The known case: a design point setting the tyre size gets the max motor speed of that tyre's radius."""
    from evbench.studies.derive import derive_vehicle

    vid = "tesla_m3_srp_2021"
    base = builtin_vehicles()[vid]
    for size in ("235/45 R18", "245/40 R20", "225/55 R17"):
        point = derive_vehicle(base, {"tires.front.size": size, "tires.rear.size": size})
        want = _imported(vid, {"tire_front": size, "tire_rear": size}).drive_units[0].max_speed_radps
        assert point.drive_units[0].max_speed_radps == pytest.approx(want, rel=1e-12), size
    assert (
        derive_vehicle(base, {"tires.rear.size": "245/40 R20", "tires.front.size": "245/40 R20"})
        .drive_units[0]
        .max_speed_radps
        < 0.97 * base.drive_units[0].max_speed_radps
    )  # larger radius: lower motor speed


def test_given_and_noted_values_are_never_overwritten():
    v = builtin_vehicles()["tesla_m3_srp_2021"]
    path, tyre = "drive_units.rear.max_speed_radps", {"tires.front.size": "245/40 R20", "tires.rear.size": "245/40 R20"}
    given = v.with_changes({path: 1800.0})
    noted = v.with_changes({path: 1800.0}, note="a design step's own rule")
    for car in (given, noted):
        edited = car.with_changes(tyre)
        assert edited.drive_units[0].max_speed_radps == 1800.0
        assert edited.estimated.get(path) == car.estimated.get(path)
    assert v.with_changes(tyre).drive_units[0].max_speed_radps != v.drive_units[0].max_speed_radps


def test_an_edit_outside_the_sheet_ranges_follows_too():
    """A sweep may leave the sheet's ranges (a gear ratio of 30): the estimate follows as the import's rule
    would, here clipped to the top of the motor-speed range."""
    v = builtin_vehicles()["tesla_m3_srp_2021"]
    edited = v.with_changes({"drive_units.rear.gear_ratio": 30.0})
    assert edited.drive_units[0].max_speed_radps * RPM_PER_RADPS == pytest.approx(MOTOR_MAX_SPEED_RANGE_RPM[1])
    assert edited.estimated["drive_units.rear.max_speed_radps"].endswith("clipped to 6000-22000 rpm")


AUDIT_SHEETS = [
    Path(__file__).parent / "data" / "unseen_fleet.csv",
    *(Path(__file__).parent.parent / "benchmarks" / "data" / f"edge_fleet{n}.csv" for n in ("", "_2", "_3", "_4")),
    Path(__file__).parent.parent / "benchmarks" / "data" / "holdout_fleet.csv",
]


def audit_cases(sheet: Path, edits: list[tuple[str, Edit]] = EDITS):
    """``(car, edit name, with_changes paths, the import's vehicle)`` of every edit of ``edits`` the import
    accepts for a car of ``sheet``."""
    cars = read_spec_sheet(sheet)
    for i, row in enumerate(read_rows(sheet), start=2):
        v = cars[str(row["id"]).strip()]
        for name, edit in edits:
            found = edit(v)
            if found is None:
                continue
            cells, changes = found
            try:
                want = vehicle_from_spec({**row, **cells}, f"{sheet} row {i} ({v.id})")
            except InputError:
                continue  # the import refuses the value for this car (a DC power beside 'none')
            yield v, name, changes, want


@pytest.mark.parametrize("sheet", AUDIT_SHEETS, ids=[p.stem for p in AUDIT_SHEETS])
def test_the_audit_sheets_follow_like_the_import(sheet: Path):
    """The same on the audit sheets (a 45 km/h quadricycle without DC inlet, vans, pickups, sports cars): every
    edit the import accepts for a car gives the import's vehicle."""
    failures, cases = [], 0
    for v, name, changes, want in audit_cases(sheet):
        cases += 1
        failures += [f"{v.id} {name}: {d}" for d in _differences(v.with_changes(changes, rederive=True), want)]
    assert cases > 100 and failures == [], "\n".join(failures[:40])


def _in_wheel_rear(v: Vehicle) -> dict[str, object]:
    """``with_changes`` paths turning the rear unit of ``v`` into two direct-drive in-wheel machines with the
    same wheel torque and wheel speed."""
    du = v.drive_unit("rear")
    return {
        "drive_units.rear.layout": "in_wheel",
        "drive_units.rear.gear_ratio": 1.0,
        "drive_units.rear.peak_torque_nm": du.peak_torque_nm * du.gear_ratio,
        "drive_units.rear.max_speed_radps": du.max_speed_radps / du.gear_ratio,
    }


@pytest.mark.parametrize("vid", ["tesla_m3_srp_2021", "hyundai_ioniq5_726_awd_2021"])
def test_an_in_wheel_layout_and_a_sheet_input_in_one_edit(vid: str):
    """The sheet has no layout column, so the import's chassis is a central car's. An edit making the rear
    unit in-wheel together with a sheet input took that chassis (M3 + 150 kg: rear unsprung mass 44.8 kg
    instead of 148.9 kg with the machines); it now equals the two edits one after the other, values and notes
    (the second edit dropped the chassis.rear notes: its unsprung mass, not the import's, did not follow)."""
    from evbench.components.machine.scaled import added_unsprung_mass_kg

    v = builtin_vehicles()[vid]
    hub = v.with_changes(_in_wheel_rear(v), rederive=True)
    failures, cases = [], 0
    for name, edit in EDITS:
        found = edit(v)
        if found is None or any(p.startswith("drive_units.rear.") for p in found[1]):
            continue
        cases += 1
        one = v.with_changes({**_in_wheel_rear(v), **found[1]}, rederive=True)
        failures += [f"{name}: {d}" for d in _differences(one, hub.with_changes(found[1], rederive=True))]
    assert cases > 20 and failures == [], "\n".join(failures[:40])
    heavier = {"mass.curb_mass_kg": v.mass.curb_mass_kg + 150.0}
    one = v.with_changes({**_in_wheel_rear(v), **heavier}, rederive=True)
    central = v.with_changes(heavier, rederive=True)
    added = added_unsprung_mass_kg(one.drive_unit("rear"))
    assert added > 10.0
    assert one.chassis.rear.unsprung_mass_kg == pytest.approx(central.chassis.rear.unsprung_mass_kg + added, rel=1e-12)
    assert one.chassis.front.unsprung_mass_kg == pytest.approx(central.chassis.front.unsprung_mass_kg, rel=1e-12)
    assert note_of(hub.with_changes(heavier, rederive=True).estimated, "chassis.rear.unsprung_mass_kg") is not None


def test_a_value_set_with_its_section_is_given():
    """A published value or an estimate changed by passing its whole section (``{"aero": ...}``) is the
    user's, as when set by its path: its note went only by path (the Mokka-e's c_d 0.35 kept the note naming
    the source of 0.32). A value the section gives unchanged keeps its note."""
    m = builtin_vehicles()["opel_mokkae_2021"]
    for aero in (
        {**m.aero.model_dump(), "drag_coefficient": 0.35},
        m.aero.model_copy(update={"drag_coefficient": 0.35}),
    ):
        edited = m.with_changes({"aero": aero})
        assert "aero.drag_coefficient" not in edited.estimated
        assert edited.estimated["aero.frontal_area_m2"] == m.estimated["aero.frontal_area_m2"]
        assert edited == m.with_changes({"aero.drag_coefficient": 0.35})
    v = builtin_vehicles()["tesla_m3_srp_2021"]
    assert "aero.frontal_area_m2" in v.estimated  # from width and height
    edited = v.with_changes({"aero": {**v.aero.model_dump(), "frontal_area_m2": 2.3}})
    assert edited == v.with_changes({"aero.frontal_area_m2": 2.3}) and "aero.frontal_area_m2" not in edited.estimated


def test_a_group_note_partly_followed_stays_on_the_rest():
    """A designed rear spring (its own note) inside the chassis.rear estimate: an edit the rest of the group
    follows dropped the group's note, so the other rear values silently counted as given from then on."""
    v = builtin_vehicles()["tesla_m3_srp_2021"]
    designed = v.with_changes({"chassis.rear.spring_rate_n_per_m": 40000.0}, note="designed: a test")
    heavier = {"mass.curb_mass_kg": v.mass.curb_mass_kg + 150.0}
    edited = designed.with_changes(heavier, rederive=True)
    assert edited.chassis.rear.spring_rate_n_per_m == 40000.0
    assert edited.estimated["chassis.rear.spring_rate_n_per_m"] == "designed: a test"
    assert edited.estimated["chassis.rear"] == v.estimated["chassis.rear"]
    damper = edited.chassis.rear.damper_bump_ns_per_m
    assert (
        damper
        == v.with_changes(heavier, rederive=True).chassis.rear.damper_bump_ns_per_m
        != v.chassis.rear.damper_bump_ns_per_m
    )
