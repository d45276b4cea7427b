"""Property tests (hypothesis) of the spec-sheet parser: valid rows parse, bad cells give InputError only."""

from __future__ import annotations

import csv
import math
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import evbench
from evbench.core.errors import InputError
from evbench.params.spec_sheet import read_rows, read_spec_sheet, vehicle_from_spec

SPECS = Path(evbench.__file__).parent / "data" / "fleet" / "specs.csv"
BASE = read_rows(SPECS)
# optional column -> the Vehicle.estimated path its estimate is recorded under
OPTIONAL = {
    "curb_mass_kg": "mass.curb_mass_kg",
    "test_mass_kg": "mass.test_mass_kg",
    "front_axle_load_fraction": "mass.front_axle_load_frac",
    "track_front_mm": "dimensions.track_front_m",
    "track_rear_mm": "dimensions.track_rear_m",
    "ground_clearance_mm": "dimensions.ground_clearance_m",
    "drag_coefficient": "aero.drag_coefficient",
    "frontal_area_m2": "aero.frontal_area_m2",
    "rolling_resistance_coefficient": "tires.rolling_resistance_coefficient",
    "auxiliary_power_kw": "auxiliaries.power_w",
    "tire_front": "tires.front",
    "tire_rear": "tires.rear",
    "motor_rear_torque_nm": "drive_units.rear.peak_torque_nm",
    "gear_ratio_rear": "drive_units.rear.gear_ratio",
    "top_speed_kmh": "max_speed_mps",
    "cells_series": "battery.cells_series",
    "cells_parallel": "battery.cells_parallel",
    "pack_nominal_voltage_v": "battery.nominal_voltage_v",
    "dc_charge_max_kw": "charging.dc_max_power_w",
    "dc_charge_mean_kw": "charging.dc_mean_power_w",
    "cell_chemistry": "battery.chemistry",
    "cell_format": "battery.cell_format",
    "height_mm": "dimensions.height_m",
}
REAR_ONLY = ("motor_rear_torque_nm", "gear_ratio_rear")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sets(st.sampled_from(sorted(OPTIONAL))), st.sampled_from(range(len(BASE))))
def test_blanking_optional_cells_always_estimates(blank, idx):
    """A blank optional cell is estimated and marked; a given one is used and not marked."""
    row = dict(BASE[idx])
    for col in blank:
        row[col] = ""
    try:
        v = vehicle_from_spec(row, "prop")
    except InputError as exc:  # a blanked pair may become inconsistent: must be a clean one-liner
        assert "\n" not in str(exc)
        return
    has_rear = any(du.axle == "rear" for du in v.drive_units)
    for col, path in OPTIONAL.items():
        if col in REAR_ONLY and not has_rear:
            continue
        given = str(row.get(col) or "").strip() != ""
        assert (path in v.estimated) is not given, f"{col}: given={given}, estimated={v.estimated.get(path)!r}"
    assert math.isfinite(v.mass.test_mass_kg) and v.battery.net_energy_j > 0


@settings(max_examples=80, deadline=None)
@given(
    st.sampled_from(
        [
            "curb_mass_kg",
            "length_mm",
            "drag_coefficient",
            "battery_net_kwh",
            "motor_rear_power_kw",
            "cells_series",
            "gear_ratio_rear",
            "top_speed_kmh",
        ]
    ),
    st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6), st.integers(-(10**6), 10**6)),
)
def test_arbitrary_cell_values_never_crash(col, value):
    row = dict(BASE[0])
    row[col] = str(value)
    try:
        v = vehicle_from_spec(row, "prop")
    except InputError as exc:
        assert "\n" not in str(exc)
        return
    assert v.mass.test_mass_kg > 0


def test_csv_roundtrip_of_shipped_sheet(tmp_path):
    p = tmp_path / "copy.csv"
    with SPECS.open() as src, p.open("w") as dst:
        dst.write(src.read())
    with p.open() as fh:
        n = sum(1 for _ in csv.DictReader(fh))
    assert len(read_spec_sheet(p)) == n
