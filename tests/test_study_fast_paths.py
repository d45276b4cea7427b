"""The study's fast paths give what the plain paths give: the top-speed search that stops each variant's
force grid early, and the derive step that validates only the parts of the vehicle a design point changes."""

from __future__ import annotations

import numpy as np
import pytest

from evbench.components.drivetrain import power_limited_force_grid
from evbench.components.road_load import aero_drag_n, rolling_resistance_n
from evbench.core.errors import InputError
from evbench.maneuvers.acceleration import GRID_STEP_MPS, TopSpeedLimit, _top_speeds
from evbench.maneuvers.packing import pack_for
from evbench.models.longitudinal import LongitudinalSettings
from evbench.params import derived
from evbench.params.step_notes import note_step_values
from evbench.params.vehicle import Vehicle
from evbench.studies import derive


def _first_short_speed_full_grid(arr, settings: LongitudinalSettings) -> np.ndarray:
    """The power/resistance balance of every variant on the whole grid: highest grid speed before the first
    speed whose force is short of the road load (m/s)."""
    veh = arr.vehicle
    v = np.linspace(1.0, 120.0, round((120.0 - 1.0) / GRID_STEP_MPS) + 1)
    f_res = (
        aero_drag_n(settings.air_density_kgpm3, veh.cda[:, None], v) + rolling_resistance_n(veh.mass, veh.crr)[:, None]
    )
    f_cap = np.zeros((veh.mass.size, v.size))
    lim = np.zeros(f_cap.shape, dtype=np.int64)
    p_avail = veh.p_batt_max - veh.p_aux
    power_limited_force_grid(arr.axles, arr.tables, v, p_avail, veh.p_sys, f_cap, lim, arr.slip, f_res, True)
    short = ~(f_cap >= f_res)
    first = np.where(short.any(axis=1), short.argmax(axis=1), v.size)
    return np.where(first > 0, v[np.maximum(first - 1, 0)], 0.0)


def test_top_speed_search_matches_the_whole_grid(fleet):
    """Every built-in car, and one with a weak machine (the power balance binds below the caps): the top
    speed is the electronic/motor-speed cap or the full grid's power balance, whichever the rule picks."""
    cars = list(fleet.values())
    weak = cars[0].with_changes({"drive_units.0.peak_power_w": 40e3, "max_speed_mps": 80.0})
    cars.append(weak)
    settings = LongitudinalSettings(record=False)
    arr = pack_for(cars, settings)
    top, reasons = _top_speeds(arr, settings)
    v_power = _first_short_speed_full_grid(arr, settings)
    power_bound = np.array([r not in (TopSpeedLimit.ELECTRONIC, TopSpeedLimit.MOTOR_SPEED) for r in reasons])
    assert power_bound[-1] and power_bound.sum() < len(cars)  # both branches of the rule are exercised
    np.testing.assert_allclose(top[power_bound], v_power[power_bound], rtol=0, atol=1e-3)
    assert np.all(v_power[~power_bound] >= top[~power_bound] - 0.1)


def _with_changes_validating_all(car: Vehicle, changes: dict, note=None, rederive=None) -> Vehicle:
    """The specification of ``Vehicle.with_changes``: every sub-model dumped, the paths set, the notes
    updated, the dependents re-derived, and the whole vehicle validated again (no sub-model reused)."""
    data = car.model_dump(mode="python")
    data["drive_units"] = [dict(d) for d in data["drive_units"]]
    estimated, changed = dict(car.estimated), set()
    for path, value in changes.items():
        derived._set(data, path, value)
        changed.add(path)
        if note is None:
            derived.mark_given(estimated, path)
        else:
            estimated[path] = note
    if rederive or (rederive is None and note is None):
        skip = () if rederive else ("simple chassis",)
        derived.rederive(data, estimated, changed, skip=skip)
        for follow in derived.ESTIMATE_FOLLOWERS:  # the spec-sheet estimates that follow their inputs
            follow(car, data, estimated, changed, skip)
    elif note is not None:  # a design step: the rules' values it sets or keeps get its note
        note_step_values(data, estimated, changed, note)
    data["estimated"] = estimated
    return Vehicle.model_validate(data)


def _change_sets(car: Vehicle) -> list[tuple[dict, dict]]:
    """Changes reaching every re-derivation rule, a note, no re-derivation, and a whole sub-model."""
    ax = car.drive_units[0].axle.value
    return [
        ({"mass.curb_mass_kg": car.mass.curb_mass_kg + 100.0}, {}),  # test mass
        ({"mass.curb_mass_kg": car.mass.curb_mass_kg + 100.0}, {"rederive": True}),  # + the simple chassis
        ({"dimensions.height_m": car.dimensions.height_m + 0.05}, {"rederive": True}),  # CG height, chassis
        ({"tires.front.size": car.tires.rear.size, "tires.rear.size": car.tires.front.size}, {}),  # wheel inertia
        ({f"drive_units.{ax}.peak_torque_nm": car.drive_units[0].peak_torque_nm * 1.1}, {"rederive": True}),
        ({"charging.dc_max_power_w": 1.2 * (car.charging.dc_max_power_w or 75e3)}, {}),  # regen limit
        ({"aero.drag_coefficient": 0.3, "mass.test_mass_kg": car.mass.test_mass_kg + 5.0}, {"note": "a rule"}),
        ({"mass.curb_mass_kg": car.mass.curb_mass_kg + 50.0}, {"rederive": False}),
        ({"chassis": car.chassis.model_dump(), "max_speed_mps": 40.0}, {"note": "a rule"}),
    ]


def test_with_changes_equals_validating_everything(fleet):
    """Every built-in car: ``with_changes`` (only the sub-models its paths and their re-derivation touch
    validated again) gives the vehicle and notes (in order) of validating the whole changed vehicle, and keeps
    the untouched sub-models as they are."""
    for car in fleet.values():
        for changes, kw in _change_sets(car):
            got = car.with_changes(changes, **kw)
            want = _with_changes_validating_all(car, changes, **kw)
            assert got == want, (car.id, changes, kw)
            assert list(got.estimated.items()) == list(want.estimated.items()), (car.id, changes, kw)
        got = car.with_changes({"mass.curb_mass_kg": car.mass.curb_mass_kg + 100.0})
        # the machine speed estimate follows the mass (tyre slip at top speed): the drive units may change
        assert got.mass != car.mass and got.chassis is car.chassis and got.aero is car.aero
        assert got.dimensions is car.dimensions and got.battery is car.battery


def test_with_changes_still_validates_what_it_changes(fleet):
    """A change of a kept sub-model's neighbour is checked: a curb mass above the test mass (no
    re-derivation) and a wheelbase longer than the car are refused in one line naming the field."""
    car = fleet["vw_id3_properf_2020"]
    with pytest.raises(InputError, match="test_mass_kg .* below curb_mass_kg"):
        car.with_changes({"mass.curb_mass_kg": car.mass.test_mass_kg + 10.0}, rederive=False)
    with pytest.raises(InputError, match="wheelbase_m .* must be shorter than length_m"):
        car.with_changes({"dimensions.wheelbase_m": car.dimensions.length_m + 0.1})


@pytest.mark.parametrize(
    "point",
    [
        {"topology": "AWD", "rear_power_kw": 180.0, "rear_torque_nm": 400.0, "gear_ratio": 10.5, "battery_net_kwh": 70},
        {"topology": "RWD", "battery_net_kwh": 50.0, "battery_chemistry": "LFP"},
        {"topology": "in_wheel_AWD"},
    ],
)
def test_derived_vehicle_validating_everything(fleet, point):
    """A design point's vehicle (masses and chassis set through ``with_changes``) equals the same vehicle
    validated again as a whole, and shares the base's untouched sub-models."""
    base = fleet["vw_id3_properf_2020"]
    v = derive.derive_vehicle(base, point)
    assert v == Vehicle.model_validate(v.model_dump(mode="python"))
    assert v.aero is base.aero and v.dimensions is base.dimensions and v.tires is base.tires
