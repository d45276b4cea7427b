"""An edited ``vehicle:`` file follows the spec-sheet estimates as ``with_changes`` and the import do.

``evbench vehicle show ID --yaml`` writes every estimated value the import derives from the car's other
values into the file's ``derived:`` record; reading the file, a value still as recorded follows the file's
inputs (the tyre size edited: the maximum motor speed follows), an edited one counts as given. For every
built-in sheet car and every edit of ``test_estimates_follow_inputs``, the file edited in that input reads to
the vehicle the import gives with the cell edited, and to ``with_changes`` of it.
"""

from __future__ import annotations

import copy
from functools import cache

import pytest
import yaml

from evbench.core.yaml_io import dump_yaml
from evbench.params.derived import note_of, rule_for
from evbench.params.io import (
    _KEEP,
    _OUT_SUFFIX,
    _io_leaves,
    _to_io,
    builtin_vehicles,
    vehicle_from_dict,
    vehicle_to_dict,
)
from evbench.params.vehicle import Vehicle
from test_estimates_follow_inputs import AUDIT_SHEETS, EDITS, IDS, _differences, _imported, audit_cases


@cache
def _written(vid: str) -> str:
    return dump_yaml(vehicle_to_dict(builtin_vehicles()[vid]))


def _load(text: str) -> dict:
    return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))  # libyaml when there: faster


def _read(text: str) -> Vehicle:
    return vehicle_from_dict(_load(text), "edited.yaml")


def _set_in_file(body: dict, si_path: str, value: object) -> None:
    """Set the SI ``value`` of ``si_path`` in the file's ``vehicle:`` mapping, in the file's key and unit."""
    *parents, key = si_path.split(".")
    node = body
    for part in parents:
        node = next(du for du in node if du["axle"] == part) if isinstance(node, list) else node[part]
    for si, (io, factor) in _OUT_SUFFIX.items():
        if key.endswith(si) and key not in _KEEP and isinstance(value, int | float):
            key, value = key[: -len(si)] + io, value * factor
            break
    assert key in node, (si_path, key)
    node[key] = value


def _edited_file(vid: str, changes: dict[str, object], text: str | None = None) -> str:
    """The file of built-in car ``vid`` (or ``text``) with ``changes`` (SI paths and values) made in it."""
    data = copy.deepcopy(_load(text or _written(vid)))
    for path, value in changes.items():
        _set_in_file(data["vehicle"], path, value)
    return yaml.dump(data, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False)


@cache
def _recorded(vid: str) -> frozenset[str]:
    """SI paths of the values the file of ``vid`` records in ``derived:`` (the ones that follow)."""
    record, dump = _load(_written(vid))["vehicle"]["derived"], builtin_vehicles()[vid].model_dump(mode="json")
    return frozenset(si for si, io, _ in _io_leaves(dump, _to_io(dump)) if io in record)


def _follows(v: Vehicle, path: str) -> bool:
    return path in _recorded(v.id)


def test_the_file_records_the_spec_estimates():
    """The record names the estimates that follow (the max motor speed, not only the rule-derived values)."""
    record = _load(_written("tesla_m3_srp_2021"))["vehicle"]["derived"]
    assert float(record["drive_units.rear.max_speed_rpm"]) == pytest.approx(16621.09844914039, rel=1e-12)
    assert "battery.gross_energy_kwh" in record and "mass.test_mass_kg" in record
    assert "battery.net_energy_kwh" not in record and "mass.curb_mass_kg" not in record  # given


@pytest.mark.parametrize("name,edit", EDITS, ids=[n for n, _ in EDITS])
def test_an_edited_file_follows_like_the_import(name, edit):
    """show --yaml, edit the input in the file, read == the import with the cell edited == with_changes."""
    failures = []
    for vid in IDS:
        v = builtin_vehicles()[vid]
        found = edit(v)
        if found is None:
            continue
        cells, changes = found
        read = _read(_edited_file(vid, changes))
        failures += [f"{vid} import: {d}" for d in _differences(read, _imported(vid, cells))]
        failures += [f"{vid} with_changes: {d}" for d in _differences(read, v.with_changes(changes, rederive=True))]
    assert failures == [], "\n".join(failures[:40])


AUDIT_EDITS = [
    (n, e)
    for n, e in EDITS
    if n in ("tyre size", "curb_mass_kg", "battery_net_kwh", "motor_rear_power_kw", "top_speed_kmh", "width_mm")
]


@pytest.mark.parametrize("sheet", AUDIT_SHEETS, ids=[p.stem for p in AUDIT_SHEETS])
def test_the_audit_sheets_edited_files_follow_like_the_import(sheet):
    """The same for the cars of the audit sheets (vans, pickups, a quadricycle without DC inlet): every edit
    the import accepts of tyre size, curb mass, battery energy, machine power, top speed and width, made in
    the car's file, reads to the import's vehicle."""
    failures, cases, texts = [], 0, {}
    for v, name, changes, want in audit_cases(sheet, AUDIT_EDITS):
        cases += 1
        text = texts.setdefault(v.id, dump_yaml(vehicle_to_dict(v)))
        failures += [f"{v.id} {name}: {d}" for d in _differences(_read(_edited_file(v.id, changes, text)), want)]
    assert cases >= 20 and failures == [], "\n".join(failures[:40])


def test_the_tyre_edit_as_text_through_the_cli(tmp_path):
    """The README tour: `vehicle show --yaml > m3.yaml`, change the tyre lines, load the file."""
    from typer.testing import CliRunner

    import evbench
    from evbench.cli import app

    out = CliRunner().invoke(app, ["vehicle", "show", "tesla_m3_srp_2021", "--yaml"])
    assert out.exit_code == 0 and out.stdout.count("size: 235/45 R18") == 2
    path = tmp_path / "m3.yaml"
    path.write_text(out.stdout.replace("size: 235/45 R18", "size: 245/40 R20"))
    read = evbench.load_vehicle(str(path))
    want = _imported("tesla_m3_srp_2021", {"tire_front": "245/40 R20", "tire_rear": "245/40 R20"})
    assert _differences(read, want) == []
    assert read.drive_units[0].max_speed_radps == pytest.approx(1653.46, abs=0.01)  # was 1740.56 rad/s


def test_an_unedited_file_reads_back_to_the_car_bit_for_bit():
    """No edit: the same vehicle to the bit (every value, every note and their order), and the same file again;
    also for the cars of the test and audit sheets. The writer picks the decimal that reads back exactly
    (58.0 kWh, not 57.99999999999999) and km/h is read as the import reads it (divided by 3.6)."""
    from pathlib import Path

    from evbench.params.spec_sheet import read_spec_sheet

    here = Path(__file__).parent
    cars = [builtin_vehicles()[vid] for vid in IDS]
    for sheet in ("unseen_fleet.csv", "unseen_fleet_2.csv"):
        cars += list(read_spec_sheet(here / "data" / sheet).values())
    cars += list(read_spec_sheet(here.parent / "benchmarks" / "data" / "holdout_fleet.csv").values())
    assert len(cars) > 40
    for v in cars:
        text = dump_yaml(vehicle_to_dict(v))
        read = _read(text)
        assert read == v and read.model_dump(mode="json") == v.model_dump(mode="json"), v.id
        assert list(read.estimated.items()) == list(v.estimated.items()), v.id
        assert dump_yaml(vehicle_to_dict(read)) == text, v.id
    assert "net_energy_kwh: 58.0\n" in _written("tesla_m3_srp_2021")


def test_an_edited_estimate_is_kept_and_given():
    """The max motor speed edited in the file stays, and counts as given, when the tyre size changes too."""
    text = _edited_file(
        "tesla_m3_srp_2021",
        {"drive_units.rear.max_speed_radps": 1800.0, "tires.front.size": "245/40 R20", "tires.rear.size": "245/40 R20"},
    )
    read = _read(text)
    assert read.drive_units[0].max_speed_radps == pytest.approx(1800.0, rel=1e-12)
    assert note_of(read.estimated, "drive_units.rear.max_speed_radps") is None
    # the wheel inertia (a rule) and the gear ratio (given) as before: one follows, one stays
    assert read.drive_units[0].gear_ratio == 9.0
    assert read.mass.wheel_inertia_kgm2 > builtin_vehicles()["tesla_m3_srp_2021"].mass.wheel_inertia_kgm2


def test_a_value_without_its_note_is_given():
    """An estimate whose note the user deleted from ``estimated:`` counts as given: it stays."""
    data = _load(_edited_file("tesla_m3_srp_2021", {"tires.front.size": "245/40 R20", "tires.rear.size": "245/40 R20"}))
    del data["vehicle"]["estimated"]["drive_units.rear.max_speed_radps"]
    read = vehicle_from_dict(data, "edited.yaml")
    assert read.drive_units[0].max_speed_radps == builtin_vehicles()["tesla_m3_srp_2021"].drive_units[0].max_speed_radps


def test_a_file_with_an_older_record_follows_the_derived_values_only():
    """A file written before the spec estimates were recorded (``derived:`` holds the derivation rules'
    values, as numbers): the wheel inertia follows the tyre size as before, the max motor speed stays."""
    v = builtin_vehicles()["tesla_m3_srp_2021"]
    data = _load(_edited_file(v.id, {"tires.front.size": "245/40 R20", "tires.rear.size": "245/40 R20"}))
    dump = v.model_dump(mode="json")
    rules = {io for si, io, _ in _io_leaves(dump, _to_io(dump)) if rule_for(v.estimated, si) is not None}
    record = data["vehicle"]["derived"]
    data["vehicle"]["derived"] = {k: float(x) for k, x in record.items() if k in rules}
    assert len(data["vehicle"]["derived"]) < len(record)
    read = vehicle_from_dict(data, "old.yaml")
    assert read.drive_units[0].max_speed_radps == v.drive_units[0].max_speed_radps
    assert read.mass.wheel_inertia_kgm2 > v.mass.wheel_inertia_kgm2


@pytest.mark.parametrize(
    "vid, path, value",
    [
        ("opel_mokkae_2021", "aero.drag_coefficient", 0.35),
        ("opel_mokkae_2021", "aero.frontal_area_m2", 2.4),
        ("bmw_ix50_2021", "powertrain.system_power_w", 300e3),
        ("audi_q4_50_2021", "powertrain.system_power_w", 200e3),
    ],
)
def test_an_edited_published_value_is_given(vid, path, value):
    """A published value (facts file and source in its note) does not follow, so it is recorded apart
    (``derived.kept``); edited in the file, it counts as given as an edited estimate does: the note goes
    (it stayed, naming a source of another number), the file reads to ``with_changes`` and to the import
    with the cell set. Left alone, it stays with its note."""
    v = builtin_vehicles()[vid]
    assert not _follows(v, path) and note_of(v.estimated, path)[1].startswith("published")
    record = _load(_written(vid))["vehicle"]["derived"]["kept"]
    read = _read(_edited_file(vid, {path: value}))
    assert note_of(read.estimated, path) is None
    assert _differences(read, v.with_changes({path: value}, rederive=True)) == []
    assert note_of(v.with_changes({path: value}).estimated, path) is None
    if path.startswith("aero."):
        column = {"aero.drag_coefficient": "drag_coefficient", "aero.frontal_area_m2": "frontal_area_m2"}[path]
        assert _differences(read, _imported(vid, {column: value})) == []
        other = next(p for p in ("aero.drag_coefficient", "aero.frontal_area_m2") if p != path)
        assert read.estimated[other] == v.estimated[other]  # the other published value, left alone, keeps its note
    assert len(record) == (2 if vid.startswith("opel") else 1)


def test_a_file_without_the_kept_record_reads_as_before():
    """A file written before published values were recorded (no ``derived.kept``): it reads, the edited value
    is taken and, as the file cannot tell the edit, keeps its note."""
    data = _load(_edited_file("opel_mokkae_2021", {"aero.drag_coefficient": 0.35}))
    del data["vehicle"]["derived"]["kept"]
    read = vehicle_from_dict(data, "old.yaml")
    assert read.aero.drag_coefficient == 0.35
    assert read.estimated["aero.drag_coefficient"].startswith("published value")
