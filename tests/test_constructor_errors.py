"""Parameter models built in Python (``Vehicle(...)``) report a bad value as evbench's one-line InputError
naming the model, the field and the accepted range; the file readers (``model_validate``) keep theirs."""

from __future__ import annotations

import copy

import pytest
from pydantic import ValidationError

import evbench
from evbench.core.errors import EvbenchError, InputError
from evbench.params.io import vehicle_from_dict, vehicle_to_dict
from evbench.params.vehicle import MassProperties, Tire, Vehicle

M3 = "tesla_m3_srp_2021"


def _data(**section_changes) -> dict:
    data = evbench.load_vehicle(M3).model_dump()
    for section, values in section_changes.items():
        data[section] = {**data[section], **values} if isinstance(values, dict) else values
    return data


def test_a_bad_nested_value_is_one_line_naming_field_and_range():
    with pytest.raises(InputError) as exc:
        Vehicle(**_data(mass={"curb_mass_kg": -5.0}))
    err = exc.value
    assert str(err) == "Vehicle(...): mass.curb_mass_kg: Input should be greater than 0 (got -5.0); accepted: > 0.0"
    assert err.field == "mass.curb_mass_kg" and err.source == "Vehicle(...)"
    assert isinstance(err, ValueError) and isinstance(err, EvbenchError)  # caught as before by except ValueError


def test_an_unknown_key_names_the_accepted_ones():
    with pytest.raises(
        InputError, match=r"Vehicle\(\.\.\.\): mass\.curb_mas_kg: unknown key \(did you mean 'curb_mass_kg'\?\)"
    ):
        Vehicle(**_data(mass={"curb_mas_kg": 1.0}))


def test_sub_models_and_model_validators_too():
    with pytest.raises(InputError, match=r"^Tire\(\.\.\.\): size: tyre code 'abc' does not parse; accepted: ISO"):
        Tire(size="abc")
    with pytest.raises(InputError, match=r"^MassProperties\(\.\.\.\): curb_mass_kg 100.0 outside 300-6000 kg$"):
        MassProperties(
            curb_mass_kg=100, test_mass_kg=200, front_axle_load_frac=0.5, cg_height_m=0.5, wheel_inertia_kgm2=1
        )


def test_a_valid_construction_is_the_vehicle():
    v = evbench.load_vehicle(M3)
    assert Vehicle(**v.model_dump()) == v


def test_model_validate_keeps_pydantic_errors_for_the_file_readers():
    """The readers convert pydantic's error with their file's name and units; the constructor's conversion
    must not run inside them (nor for nested models), so their messages stay as they were."""
    with pytest.raises(ValidationError) as exc:
        Vehicle.model_validate(_data(mass={"curb_mass_kg": -5.0}))
    assert exc.value.errors()[0]["loc"] == ("mass", "curb_mass_kg")
    body = copy.deepcopy(vehicle_to_dict(evbench.load_vehicle(M3)))
    body["vehicle"]["drive_units"][0]["peak_power_kw"] = -1
    with pytest.raises(InputError) as file_exc:
        vehicle_from_dict(body, "car.yaml")
    assert str(file_exc.value).startswith(
        "car.yaml: drive_units.0.peak_power_kw: Input should be greater than 0 (got -1)"
    )


@pytest.mark.parametrize(
    ("vehicle_id", "section", "key", "value", "expected"),
    [
        (
            "bmw_ix50_2021",
            "powertrain",
            "system_power_kw",
            -5,
            "powertrain.system_power_kw: Input should be greater than 0 (got -5)",
        ),
        (
            M3,
            "drive_units",
            "max_speed_rpm",
            -100.0,
            "drive_units.0.max_speed_rpm: Input should be greater than 0 (got -100)",
        ),
    ],
)
def test_a_file_error_names_the_field_and_value_as_the_file_writes_them(vehicle_id, section, key, value, expected):
    """A kW / rpm field of a vehicle file is reported as the file spells it, with the file's number (not
    powertrain.system_power_w and -5000 W)."""
    body = copy.deepcopy(vehicle_to_dict(evbench.load_vehicle(vehicle_id)))
    target = body["vehicle"][section]
    (target[0] if isinstance(target, list) else target)[key] = value
    with pytest.raises(InputError) as exc:
        vehicle_from_dict(body, "car.yaml")
    assert str(exc.value).startswith(f"car.yaml: {expected}")
