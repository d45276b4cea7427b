"""Spec-sheet import: one row a vehicle, the exact column names of ``shared/data/fleet/specs.csv``.

Empty cells are estimated (fleet regression or documented default, see :mod:`evbench.params.estimate`)
and recorded in ``Vehicle.estimated``. Bad cells raise a one-line :class:`~evbench.core.errors.InputError`
naming file, row and column.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from pathlib import Path

from pydantic import ValidationError

from ..components.tire.size import parse_tire_size
from ..core.errors import InputError
from ..core.units import J_PER_KWH, KMH_PER_MPS, RADPS_PER_RPM
from . import estimate as est
from .base import validation_error_to_input_error
from .chassis import estimate_chassis
from .vehicle import BodyType, CellChemistry, CellFormat, MotorType, Vehicle

NUMERIC_COLUMNS = (
    "model_year", "curb_mass_kg", "test_mass_kg", "front_axle_load_fraction", "length_mm", "width_mm",
    "height_mm", "wheelbase_mm", "track_front_mm", "track_rear_mm", "ground_clearance_mm",
    "drag_coefficient", "frontal_area_m2", "rolling_resistance_coefficient", "auxiliary_power_kw",
    "motor_front_power_kw", "motor_front_torque_nm", "motor_rear_power_kw", "motor_rear_torque_nm",
    "gear_ratio_front", "gear_ratio_rear", "top_speed_kmh", "battery_gross_kwh", "battery_net_kwh",
    "cells_series", "cells_parallel", "pack_nominal_voltage_v", "dc_charge_max_kw", "dc_charge_mean_kw",
    "real_accel_0_100_s", "real_wltp_consumption_kwh_100km", "real_wltp_range_km",
    "real_ecotest_consumption_kwh_100km", "real_dc_charge_10_80_min", "real_trunk_volume_l",
    "real_slalom_18m_kmh", "price_eur",
)  # fmt: skip
TEXT_COLUMNS = (
    "id", "name", "body", "tire_front", "tire_rear", "drive", "motor_front_type", "motor_rear_type",
    "cell_chemistry", "cell_format", "notes",
)  # fmt: skip
COLUMNS = ("id", "name", *NUMERIC_COLUMNS, *TEXT_COLUMNS[2:])
# plausible range of each numeric column (inclusive); outside -> InputError naming the range
RANGES = {
    "model_year": (1990, 2100), "curb_mass_kg": (300, 6000), "test_mass_kg": (300, 7000),
    "front_axle_load_fraction": (0.2, 0.8), "length_mm": (2000, 7000), "width_mm": (1200, 2600),
    "height_mm": (1000, 3000), "wheelbase_mm": (1500, 4500), "track_front_mm": (1000, 2200),
    "track_rear_mm": (1000, 2200), "ground_clearance_mm": (50, 400), "drag_coefficient": (0.1, 1.2),
    "frontal_area_m2": (1.0, 6.0), "rolling_resistance_coefficient": (0.003, 0.03), "auxiliary_power_kw": (0, 5),
    "motor_front_power_kw": (1, 1500), "motor_rear_power_kw": (1, 1500), "motor_front_torque_nm": (10, 20000),
    "motor_rear_torque_nm": (10, 20000), "gear_ratio_front": (1, 25), "gear_ratio_rear": (1, 25),
    "top_speed_kmh": (50, 450), "battery_gross_kwh": (5, 300), "battery_net_kwh": (5, 300),
    "cells_series": (1, 400), "cells_parallel": (1, 200), "pack_nominal_voltage_v": (100, 1000),
    "dc_charge_max_kw": (1, 1000), "dc_charge_mean_kw": (1, 1000),
}  # fmt: skip
# zero is a valid value here; real_* zeros are read as unknown
ZERO_ALLOWED = ("auxiliary_power_kw", "price_eur")
REQUIRED = ("id", "name", "length_mm", "width_mm", "wheelbase_mm", "drive")
HEIGHT_DEFAULT_M = {"suv": 1.65, "van": 1.85, "pickup": 1.80, "hatchback": 1.50}
HEIGHT_OTHER_M = 1.45
DRIVES = ("FWD", "RWD", "AWD")


def _choices(enum) -> str:
    return ", ".join(e.value for e in enum)


class _Row:
    """Typed access to one spec-sheet row with error messages naming file, row and column."""

    def __init__(self, raw: Mapping[str, object], source: str) -> None:
        self.raw = raw
        self.source = source
        self.values: dict[str, object] = {}
        for col in NUMERIC_COLUMNS:
            v = raw.get(col)
            if v is None or (isinstance(v, str) and not v.strip()):
                self.values[col] = None
                continue
            try:
                f = float(str(v).strip()) if isinstance(v, str) else float(v)  # type: ignore[arg-type]
            except (TypeError, ValueError):
                raise InputError(f"not a number: {v!r}", source=source, field=col) from None
            if not math.isfinite(f):
                raise InputError(f"not a finite number: {v!r}", source=source, field=col)
            if f < 0:
                raise InputError(f"negative value {f:g}; accepted: >= 0", source=source, field=col)
            if f == 0 and col not in ZERO_ALLOWED and not col.startswith("real_"):
                raise InputError("zero; accepted: > 0 (leave the cell empty if unknown)", source=source, field=col)
            lo, hi = RANGES.get(col, (0.0, math.inf))
            if f and not lo <= f <= hi:
                raise InputError(f"{f:g} outside the accepted range {lo:g}-{hi:g}", source=source, field=col)
            self.values[col] = f
        for col in TEXT_COLUMNS:
            v = raw.get(col)
            self.values[col] = None if v is None or not str(v).strip() else str(v).strip()
        for col in REQUIRED:
            if self.values.get(col) is None:
                raise InputError("required value is missing", source=source, field=col)

    def num(self, col: str) -> float | None:
        return self.values[col]  # type: ignore[return-value]

    def text(self, col: str) -> str | None:
        return self.values[col]  # type: ignore[return-value]

    def enum(self, col: str, enum, default=None):
        v = self.text(col)
        if v is None:
            return default
        for e in enum:
            if e.value.lower() == v.lower():
                return e
        raise InputError(f"unknown value {v!r}; accepted: {_choices(enum)}", source=self.source, field=col)


def vehicle_from_spec(raw: Mapping[str, object], source: str, stats: est.FleetStatistics | None = None) -> Vehicle:
    """Build a :class:`Vehicle` from one spec-sheet row, estimating empty cells."""
    stats = stats or shipped_fleet_statistics()
    r = _Row(raw, source)
    estimated: dict[str, str] = {}

    def get(col: str, path: str, rule):
        v = r.num(col)
        if v is not None:
            return v
        value, note = rule()
        estimated[path] = note
        return value

    drive = str(r.text("drive")).upper()
    if drive not in DRIVES:
        raise InputError(f"unknown drive {r.text('drive')!r}; accepted: {', '.join(DRIVES)}", source=source,
                         field="drive")  # fmt: skip
    body = r.enum("body", BodyType)
    if body is None:
        body = BodyType.SEDAN
        estimated["body_type"] = "default sedan"

    length = r.num("length_mm") * 1e-3
    width = r.num("width_mm") * 1e-3
    height_mm = r.num("height_mm")
    if height_mm is not None:
        height = height_mm * 1e-3
    elif r.num("frontal_area_m2") is not None:
        height = r.num("frontal_area_m2") / (stats.area_over_wh.value * width)
        estimated["dimensions.height_m"] = "frontal area / (" + stats.area_over_wh.note + " x width)"
    else:
        height = HEIGHT_DEFAULT_M.get(body.value, HEIGHT_OTHER_M)
        estimated["dimensions.height_m"] = f"default {height:.2f} m for {body.value}"
    wheelbase = r.num("wheelbase_mm") * 1e-3

    # battery
    gross, net = r.num("battery_gross_kwh"), r.num("battery_net_kwh")
    if gross is None and net is None:
        raise InputError("battery_gross_kwh or battery_net_kwh is required", source=source, field="battery_net_kwh")
    if net is None:
        net = gross * stats.net_over_gross.value
        estimated["battery.net_energy_j"] = stats.net_over_gross.note
    if gross is None:
        gross = net / stats.net_over_gross.value
        estimated["battery.gross_energy_j"] = stats.net_over_gross.note
    chemistry = r.enum("cell_chemistry", CellChemistry)
    if chemistry is None:
        chemistry = CellChemistry.NMC
        estimated["battery.chemistry"] = "default NMC"
    cell_format = r.enum("cell_format", CellFormat)
    if cell_format is None:
        cell_format = CellFormat.POUCH
        estimated["battery.cell_format"] = "default pouch"
    v_cell = est.CELL_VOLTAGE_V[chemistry.value]
    n_s = r.num("cells_series")
    voltage = r.num("pack_nominal_voltage_v")
    if voltage is None:
        if n_s is not None:
            voltage = n_s * v_cell
            estimated["battery.nominal_voltage_v"] = f"cells_series x {v_cell} V ({chemistry.value} cell)"
        else:
            voltage = est.PACK_VOLTAGE_DEFAULT_V
            estimated["battery.nominal_voltage_v"] = f"default {est.PACK_VOLTAGE_DEFAULT_V:.0f} V (400 V class)"
    if n_s is None:
        n_s = max(1, round(voltage / v_cell))
        estimated["battery.cells_series"] = f"pack voltage / {v_cell} V ({chemistry.value} cell)"
    n_p = r.num("cells_parallel")
    if n_p is None:
        q = est.CELL_CAPACITY_DEFAULT_AH[cell_format.value]
        n_p = max(1, round(gross * 1e3 / (voltage * q)))
        estimated["battery.cells_parallel"] = f"gross energy / (pack voltage x {q} Ah typical {cell_format.value} cell)"

    # masses
    def curb_rule():
        reg = stats.curb_mass
        if reg is None:
            raise InputError("curb_mass_kg missing and no fleet regression available", source=source,
                             field="curb_mass_kg")  # fmt: skip
        return reg(length * width, gross), reg.note

    curb = get("curb_mass_kg", "mass.curb_mass_kg", curb_rule)
    test = get("test_mass_kg", "mass.test_mass_kg",
               lambda: (curb + est.TEST_MASS_ADDER_KG, f"curb mass + {est.TEST_MASS_ADDER_KG:.0f} kg (WLTP test-mass rule)"))  # fmt: skip
    front_frac = get("front_axle_load_fraction", "mass.front_axle_load_frac",
                     lambda: (est.FRONT_LOAD_DEFAULT[drive], f"default for {drive}"))  # fmt: skip
    cg_h = height * est.CG_HEIGHT_PER_HEIGHT
    estimated["mass.cg_height_m"] = f"{est.CG_HEIGHT_PER_HEIGHT} x height (floor battery)"

    # dimensions
    def track_rule():
        return width * stats.track_over_width.value, stats.track_over_width.note

    track_f = get("track_front_mm", "dimensions.track_front_m", lambda: tuple_mm(track_rule()))
    track_r = get("track_rear_mm", "dimensions.track_rear_m", lambda: tuple_mm(track_rule()))
    gc_default = est.GROUND_CLEARANCE_DEFAULT_M.get(body.value, est.GROUND_CLEARANCE_OTHER_M)
    clearance = get("ground_clearance_mm", "dimensions.ground_clearance_m",
                    lambda: (gc_default * 1e3, f"default {gc_default * 1e3:.0f} mm for {body.value}"))  # fmt: skip

    # aero and tyres
    cd = get("drag_coefficient", "aero.drag_coefficient",
             lambda: (stats.drag_coefficient.value, stats.drag_coefficient.note))  # fmt: skip
    area = get("frontal_area_m2", "aero.frontal_area_m2",
               lambda: (stats.area_over_wh.value * width * height, stats.area_over_wh.note + " x width x height"))  # fmt: skip
    crr = get("rolling_resistance_coefficient", "tires.rolling_resistance_coefficient",
              lambda: (est.ROLLING_RESISTANCE_DEFAULT, f"default {est.ROLLING_RESISTANCE_DEFAULT} (label class B/C)"))  # fmt: skip
    tf, tr = r.text("tire_front"), r.text("tire_rear")
    for col, code in (("tire_front", tf), ("tire_rear", tr)):
        if code is not None:
            parse_tire_size(code, source=source, field=col)
    if tf is None and tr is None:
        code = next(c for m, c in est.TIRE_BY_MASS if test < m)
        tf = tr = code
        estimated["tires.front"] = estimated["tires.rear"] = f"default {code} for test mass {test:.0f} kg"
    elif tf is None:
        tf = tr
        estimated["tires.front"] = "same as rear"
    elif tr is None:
        tr = tf
        estimated["tires.rear"] = "same as front"
    r_front = parse_tire_size(tf).unloaded_radius_m
    r_rear = parse_tire_size(tr).unloaded_radius_m
    r_dyn = {"front": parse_tire_size(tf).dynamic_radius_m, "rear": parse_tire_size(tr).dynamic_radius_m}
    r0 = 0.5 * (r_front + r_rear)
    m_wheel = est.WHEEL_MASS_AT_R034_KG * (r0 / 0.34) ** 2
    j_wheel = est.WHEEL_GYRATION_FRACTION * m_wheel * r0**2
    estimated["mass.wheel_inertia_kgm2"] = (
        f"{est.WHEEL_GYRATION_FRACTION} x wheel mass ({est.WHEEL_MASS_AT_R034_KG} kg at r0=0.34 m, ~r0^2) x r0^2"
    )

    # top speed
    def top_rule():
        p_tot = sum(r.num(f"motor_{ax}_power_kw") or 0.0 for ax in ("front", "rear"))
        if stats.top_speed is not None and p_tot > 0:
            return stats.top_speed(math.log(p_tot)), stats.top_speed.note
        return est.TOP_SPEED_DEFAULT_KMH, f"default {est.TOP_SPEED_DEFAULT_KMH:.0f} km/h"

    top_kmh = get("top_speed_kmh", "max_speed_mps", top_rule)

    # drive units
    axles = {"FWD": ("front",), "RWD": ("rear",), "AWD": ("front", "rear")}[drive]
    units = []
    for i, ax in enumerate(axles):
        prefix = f"drive_units.{ax}"
        mtype = r.enum(f"motor_{ax}_type", MotorType)
        if mtype is None:
            mtype = MotorType.PMSM
            estimated[f"{prefix}.motor_type"] = "default PMSM"
        power = r.num(f"motor_{ax}_power_kw")
        if power is None or power <= 0:
            raise InputError(f"required for a {drive} vehicle (peak power of the {ax} machine, kW > 0)",
                             source=source, field=f"motor_{ax}_power_kw")  # fmt: skip
        ratio = stats.torque_per_kw[mtype.value]
        torque = r.num(f"motor_{ax}_torque_nm")
        if torque is None:
            torque = power * ratio.value
            estimated[f"{prefix}.peak_torque_nm"] = ratio.note + " x power"
        gear = r.num(f"gear_ratio_{ax}")
        v_top = top_kmh / KMH_PER_MPS
        lo, hi = est.MOTOR_MAX_SPEED_RANGE_RPM
        if gear is not None:
            n_max_rpm = v_top * gear / r_dyn[ax] / RADPS_PER_RPM
            note = "top speed reached at max motor speed (v_top x gear ratio / dynamic radius)"
            if not lo <= n_max_rpm <= hi:
                n_max_rpm = min(max(n_max_rpm, lo), hi)
                note += f", clipped to {lo:.0f}-{hi:.0f} rpm"
        else:
            n_max_rpm = est.MOTOR_MAX_SPEED_DEFAULT_RPM[mtype.value]
            note = f"default {n_max_rpm:.0f} rpm for {mtype.value}"
            gear = n_max_rpm * RADPS_PER_RPM * r_dyn[ax] / v_top
            estimated[f"{prefix}.gear_ratio"] = "from default max motor speed and top speed"
        base_rpm = power * 1e3 / torque / RADPS_PER_RPM
        if n_max_rpm < base_rpm * 1.2:
            n_max_rpm = base_rpm * 1.2
            note += ", raised to 1.2 x base speed"
        estimated[f"{prefix}.max_speed_radps"] = note
        estimated[f"{prefix}.gearbox_efficiency"] = f"seed 004 Table 1: {est.GEARBOX_EFFICIENCY}"
        estimated[f"{prefix}.inverter_efficiency"] = f"seed 004 Table 1: {est.INVERTER_EFFICIENCY}"
        estimated[f"{prefix}.rotor_inertia_kgm2"] = f"{est.ROTOR_INERTIA_PER_NM} kg m2 per N m peak torque"
        units.append(
            {
                "axle": ax,
                "motor_type": mtype.value,
                "layout": "central",
                "peak_power_w": power * 1e3,
                "peak_torque_nm": torque,
                "max_speed_radps": n_max_rpm * RADPS_PER_RPM,
                "gear_ratio": gear,
                "gearbox_efficiency": est.GEARBOX_EFFICIENCY,
                "inverter_efficiency": est.INVERTER_EFFICIENCY,
                "rotor_inertia_kgm2": est.ROTOR_INERTIA_PER_NM * torque,
            }
        )
        del i

    dc_max = get("dc_charge_max_kw", "charging.dc_max_power_w",
                 lambda: (stats.dc_max_per_kwh.value * gross, stats.dc_max_per_kwh.note + " x gross energy"))  # fmt: skip
    dc_mean = get("dc_charge_mean_kw", "charging.dc_mean_power_w",
                  lambda: (stats.dc_mean_over_max.value * dc_max, stats.dc_mean_over_max.note + " x max power"))  # fmt: skip
    aux = get("auxiliary_power_kw", "auxiliaries.power_w",
              lambda: (est.AUX_POWER_DEFAULT_W / 1e3, f"default {est.AUX_POWER_DEFAULT_W:.0f} W (HVAC off)"))  # fmt: skip
    estimated["battery.efficiency"] = f"seed 004 Table 1: {est.BATTERY_EFFICIENCY}"
    estimated["charging.ac_charging_efficiency"] = f"default {est.AC_CHARGING_EFFICIENCY} (WLTP incl. charging losses)"
    estimated["brakes.regen_max_decel_mps2"] = f"default {est.REGEN_MAX_DECEL_MPS2} m/s2 blending limit"
    estimated["brakes.regen_max_power_w"] = "DC max charging power"
    estimated["brakes.regen_fade_speed_mps"] = "default 5 km/h"

    def real(col: str) -> float | None:
        v = r.num(col)
        return v if v else None

    chassis, chassis_notes = estimate_chassis(
        test, front_frac, cg_h, wheelbase, track_f * 1e-3, track_r * 1e-3, width, height, length
    )
    estimated.update(chassis_notes)
    data = {
        "id": r.text("id"),
        "name": r.text("name"),
        "model_year": int(r.num("model_year")) if r.num("model_year") else None,
        "body_type": body.value,
        "dimensions": {
            "length_m": length, "width_m": width, "height_m": height, "wheelbase_m": wheelbase,
            "track_front_m": track_f * 1e-3, "track_rear_m": track_r * 1e-3, "ground_clearance_m": clearance * 1e-3,
        },
        "mass": {"curb_mass_kg": curb, "test_mass_kg": test, "front_axle_load_frac": front_frac,
                 "cg_height_m": cg_h, "wheel_inertia_kgm2": j_wheel},
        "aero": {"drag_coefficient": cd, "frontal_area_m2": area},
        "tires": {"front": {"size": tf}, "rear": {"size": tr}, "rolling_resistance_coefficient": crr},
        "drive_units": units,
        "battery": {
            "gross_energy_j": gross * J_PER_KWH, "net_energy_j": net * J_PER_KWH, "chemistry": chemistry.value,
            "cell_format": cell_format.value, "cells_series": int(n_s), "cells_parallel": int(n_p),
            "nominal_voltage_v": voltage, "efficiency": est.BATTERY_EFFICIENCY,
        },
        "auxiliaries": {"power_w": aux * 1e3},
        "charging": {"dc_max_power_w": dc_max * 1e3, "dc_mean_power_w": dc_mean * 1e3,
                     "ac_charging_efficiency": est.AC_CHARGING_EFFICIENCY},
        "brakes": {"regen_max_decel_mps2": est.REGEN_MAX_DECEL_MPS2, "regen_max_power_w": dc_max * 1e3,
                   "regen_fade_speed_mps": est.REGEN_FADE_SPEED_MPS},
        "chassis": chassis.model_dump(),
        "max_speed_mps": top_kmh / KMH_PER_MPS,
        "real": {
            "accel_0_100_s": real("real_accel_0_100_s"),
            "wltp_consumption_kwh_100km": real("real_wltp_consumption_kwh_100km"),
            "wltp_range_km": real("real_wltp_range_km"),
            "ecotest_consumption_kwh_100km": real("real_ecotest_consumption_kwh_100km"),
            "dc_charge_10_80_min": real("real_dc_charge_10_80_min"),
            "trunk_volume_l": real("real_trunk_volume_l"),
            "slalom_18m_kmh": real("real_slalom_18m_kmh"),
            "top_speed_kmh": r.num("top_speed_kmh") or None,
            "price_eur": real("price_eur"),
        },
        "estimated": estimated,
        "source": source + (f" ({r.text('notes')})" if r.text("notes") else ""),
    }  # fmt: skip
    try:
        return Vehicle.model_validate(data)
    except ValidationError as exc:
        raise validation_error_to_input_error(exc, source) from None


def tuple_mm(value_note: tuple[float, str]) -> tuple[float, str]:
    """Convert an estimate in m to mm (spec-sheet unit)."""
    return value_note[0] * 1e3, value_note[1]


def read_rows(path: str | Path) -> list[dict[str, object]]:
    """Read the raw rows of a spec sheet (CSV, or .xlsx when openpyxl is installed)."""
    p = Path(path)
    if not p.is_file():
        raise InputError("file not found", source=str(path))
    if p.suffix.lower() in (".xlsx", ".xlsm"):
        try:
            import openpyxl
        except ImportError:
            raise InputError("reading .xlsx needs openpyxl (pip install openpyxl)", source=str(path)) from None
        ws = openpyxl.load_workbook(p, read_only=True, data_only=True).active
        it = ws.iter_rows(values_only=True)
        header = [str(h).strip() if h is not None else "" for h in next(it)]
        rows = [dict(zip(header, ["" if v is None else v for v in vals], strict=False)) for vals in it]
    else:
        try:
            with p.open(newline="", encoding="utf-8-sig") as fh:
                reader = csv.DictReader(fh)
                header = [h.strip() for h in (reader.fieldnames or [])]
                rows = [{(k or "").strip(): v for k, v in row.items()} for row in reader]
        except (UnicodeDecodeError, csv.Error) as exc:
            raise InputError(f"not a readable CSV file ({exc})", source=str(path)) from None
    unknown = [h for h in header if h and h not in COLUMNS]
    if unknown:
        raise InputError(f"unknown column(s) {', '.join(unknown)}; accepted: the columns of specs.csv",
                         source=str(path))  # fmt: skip
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise InputError(f"missing required column(s) {', '.join(missing)}", source=str(path))
    return [row for row in rows if any(str(v).strip() for v in row.values() if v is not None)]


def read_spec_sheet(path: str | Path, stats: est.FleetStatistics | None = None) -> dict[str, Vehicle]:
    """Read a spec sheet into ``{id: Vehicle}``; empty cells estimated and recorded."""
    rows = read_rows(path)
    out: dict[str, Vehicle] = {}
    for i, row in enumerate(rows, start=2):
        vid = str(row.get("id") or "").strip()
        source = f"{path} row {i}" + (f" ({vid})" if vid else "")
        if vid in out:
            raise InputError(f"duplicate id {vid!r}", source=source, field="id")
        out[vid] = vehicle_from_spec(row, source, stats)
    return out


_SHIPPED_STATS: est.FleetStatistics | None = None


def shipped_fleet_statistics() -> est.FleetStatistics:
    """Estimation statistics fitted on the shipped fleet (computed once, on first use)."""
    global _SHIPPED_STATS
    if _SHIPPED_STATS is None:
        from ..data.registry import data_path

        _SHIPPED_STATS = est.fleet_statistics(read_rows(data_path("fleet/specs.csv")))
    return _SHIPPED_STATS
