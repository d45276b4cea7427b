"""Typed, frozen vehicle parameters (SI units inside, unit suffix in every physical name).

A :class:`Vehicle` is built from subsystem models. Values that were not given but estimated or
defaulted are listed in ``Vehicle.estimated`` (dotted field path -> how it was obtained), so every
output can show which numbers are the user's and which are evbench's.
"""

from __future__ import annotations

from collections.abc import Mapping
from enum import StrEnum
from functools import cached_property
from typing import Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from ..components.tire.size import TireGeometry, parse_tire_size
from ..core.units import J_PER_KWH, RPM_PER_RADPS
from . import derived
from .base import (
    ID_PATTERN,
    Efficiency,
    Fraction,
    Frozen,
    NonNegativeFloat,
    PositiveFloat,
    validation_error_to_input_error,
)
from .change_paths import path_parent
from .charging_fields import NO_DC_CHARGING, NO_DC_CHARGING_NOTE, Charging  # noqa: F401 - public here
from .chassis import Chassis
from .step_notes import note_step_values

#: highest lift-off regeneration deceleration a vehicle file or a manoeuvre override may set, m/s^2
LIFTOFF_REGEN_MAX_MPS2 = 5.0


class MotorType(StrEnum):
    """Electric machine type: permanent-magnet, induction, electrically excited synchronous."""

    PMSM = "PMSM"
    IM = "IM"
    EESM = "EESM"


class Axle(StrEnum):
    """Axle a drive unit acts on."""

    FRONT = "front"
    REAR = "rear"


class DriveLayout(StrEnum):
    """Central machine with single-speed gearbox and differential, or two in-wheel machines on the axle."""

    CENTRAL = "central"
    IN_WHEEL = "in_wheel"


class CellChemistry(StrEnum):
    """Cathode chemistry of the battery cells."""

    NMC = "NMC"
    NCA = "NCA"
    LFP = "LFP"


class CellFormat(StrEnum):
    """Cell format."""

    CYLINDRICAL = "cylindrical"
    POUCH = "pouch"
    PRISMATIC = "prismatic"


class BodyType(StrEnum):
    """Body style."""

    SEDAN = "sedan"
    HATCHBACK = "hatchback"
    SUV = "suv"
    WAGON = "wagon"
    COUPE = "coupe"
    VAN = "van"
    CONVERTIBLE = "convertible"
    PICKUP = "pickup"


class Dimensions(Frozen):
    """Exterior dimensions (SAE J1100: L103 length, W103 width, H100 height, L101 wheelbase), m."""

    length_m: PositiveFloat
    width_m: PositiveFloat
    height_m: PositiveFloat
    wheelbase_m: PositiveFloat
    track_front_m: PositiveFloat
    track_rear_m: PositiveFloat
    ground_clearance_m: PositiveFloat

    @model_validator(mode="after")
    def _chains(self) -> Dimensions:
        if self.wheelbase_m >= self.length_m:
            raise ValueError(f"wheelbase_m {self.wheelbase_m:.3f} must be shorter than length_m {self.length_m:.3f}")
        for name in ("track_front_m", "track_rear_m"):
            if getattr(self, name) >= self.width_m:
                raise ValueError(f"{name} {getattr(self, name):.3f} must be narrower than width_m")
        return self


class MassProperties(Frozen):
    """Masses and centre of gravity. ``test_mass_kg`` is the mass simulated on cycles and manoeuvres."""

    curb_mass_kg: PositiveFloat
    test_mass_kg: PositiveFloat
    front_axle_load_frac: Fraction = Field(description="static front axle load / total, at test mass")
    cg_height_m: PositiveFloat
    wheel_inertia_kgm2: PositiveFloat = Field(description="spin inertia of one wheel with tyre")

    @model_validator(mode="after")
    def _check(self) -> MassProperties:
        if not 300.0 <= self.curb_mass_kg <= 6000.0:
            raise ValueError(f"curb_mass_kg {self.curb_mass_kg} outside 300-6000 kg")
        if self.test_mass_kg < self.curb_mass_kg:
            raise ValueError(
                f"test_mass_kg {self.test_mass_kg:.0f} kg is below curb_mass_kg {self.curb_mass_kg:.0f} kg "
                "(the test mass is the curb mass plus load)"
            )
        return self


class Aerodynamics(Frozen):
    """Drag coefficient and frontal area."""

    drag_coefficient: PositiveFloat
    frontal_area_m2: PositiveFloat

    @field_validator("drag_coefficient")
    @classmethod
    def _cd(cls, v: float) -> float:
        if not 0.1 <= v <= 1.2:
            raise ValueError(f"drag_coefficient {v} outside 0.1-1.2")
        return v

    @property
    def cda_m2(self) -> float:
        """Drag area Cd*A, m^2."""
        return self.drag_coefficient * self.frontal_area_m2


class Tire(Frozen):
    """A tyre given by its ISO metric size; geometry derived from the code.

    ``tir`` optionally names the tyre's Magic Formula property file: a ``.tir`` path (relative paths are
    taken from the vehicle file's or spec sheet's folder) or a shipped tyre id. The handling models then
    use that file as it is; without it they use the default tyre family of the size: ``family`` is
    ``summer`` (default) or ``all-season`` (see ``components.tire.family``).
    """

    size: str
    tir: str | None = None
    family: Literal["summer", "all-season"] = "summer"

    @field_validator("size")
    @classmethod
    def _parse(cls, v: str) -> str:
        return parse_tire_size(v).code

    @field_validator("tir")
    @classmethod
    def _tir(cls, v: str | None) -> str | None:
        if v is None or not str(v).strip():
            return None
        from ..components.tire.tir import check_tir_reference

        return check_tir_reference(str(v).strip())

    @model_validator(mode="after")
    def _family_or_file(self) -> Tire:
        if self.tir is not None and self.family != "summer":
            raise ValueError(
                f"family {self.family!r} applies to the default tyre only; the .tir file is used as it is "
                "(accepted: a tir file or a family, not both)"
            )
        return self

    @cached_property
    def geometry(self) -> TireGeometry:
        """Parsed geometry (width, sidewall, radii)."""
        return parse_tire_size(self.size)

    @property
    def width_m(self) -> float:
        """Section width, m."""
        return self.geometry.width_m

    @property
    def unloaded_radius_m(self) -> float:
        """Free radius, m."""
        return self.geometry.unloaded_radius_m

    @property
    def dynamic_radius_m(self) -> float:
        """Dynamic rolling radius, m."""
        return self.geometry.dynamic_radius_m


class Tires(Frozen):
    """Front and rear tyres and the rolling-resistance coefficient."""

    front: Tire
    rear: Tire
    rolling_resistance_coefficient: PositiveFloat

    @field_validator("rolling_resistance_coefficient")
    @classmethod
    def _rr(cls, v: float) -> float:
        if not 0.003 <= v <= 0.03:
            raise ValueError(f"rolling_resistance_coefficient {v} outside 0.003-0.03")
        return v


class DriveUnit(Frozen):
    """Machine(s) on one axle with gearbox and inverter.

    ``peak_power_w`` and ``peak_torque_nm`` are the axle totals (for ``in_wheel`` two machines share them);
    ``gear_ratio`` is motor speed / wheel speed (1 for in-wheel direct drive).
    """

    axle: Axle
    motor_type: MotorType
    layout: DriveLayout = DriveLayout.CENTRAL
    peak_power_w: PositiveFloat
    peak_torque_nm: PositiveFloat
    max_speed_radps: PositiveFloat
    gear_ratio: PositiveFloat
    gearbox_efficiency: Efficiency
    inverter_efficiency: Efficiency
    rotor_inertia_kgm2: NonNegativeFloat

    @model_validator(mode="after")
    def _check(self) -> DriveUnit:
        base = self.peak_power_w / self.peak_torque_nm
        if base > self.max_speed_radps:
            raise ValueError(
                f"base speed P/T = {base * RPM_PER_RADPS:.0f} rpm exceeds max speed "
                f"{self.max_speed_radps * RPM_PER_RADPS:.0f} rpm; accepted: peak_torque_nm >= "
                f"{self.peak_power_w / self.max_speed_radps:.0f} N m or max_speed_rpm >= {base * RPM_PER_RADPS:.0f}"
            )
        if self.layout == DriveLayout.IN_WHEEL and self.gear_ratio > 1.5:
            raise ValueError("in_wheel drive units are direct drive: gear_ratio must be <= 1.5")
        return self

    @property
    def n_machines(self) -> int:
        """Number of machines on the axle (1 central, 2 in-wheel)."""
        return 2 if self.layout == DriveLayout.IN_WHEEL else 1

    @property
    def base_speed_radps(self) -> float:
        """Corner speed of the torque envelope P/T, rad/s."""
        return self.peak_power_w / self.peak_torque_nm


class Battery(Frozen):
    """Traction battery: energy, cells and the simple-mode efficiency (Rosenberger et al., Table 1: 96.27 %)."""

    gross_energy_j: PositiveFloat
    net_energy_j: PositiveFloat
    chemistry: CellChemistry
    cell_format: CellFormat
    cells_series: int = Field(gt=0, le=400)
    cells_parallel: int = Field(gt=0, le=200)
    nominal_voltage_v: PositiveFloat
    efficiency: Efficiency

    @model_validator(mode="after")
    def _check(self) -> Battery:
        if self.net_energy_j > self.gross_energy_j:
            raise ValueError(
                f"net energy {self.net_energy_j / J_PER_KWH:.1f} kWh exceeds gross energy {self.gross_energy_j / J_PER_KWH:.1f} kWh; "
                "accepted: net <= gross (spec sheet: battery_net_kwh <= battery_gross_kwh)"
            )
        if not 100.0 <= self.nominal_voltage_v <= 1000.0:
            raise ValueError(f"nominal_voltage_v {self.nominal_voltage_v} outside 100-1000 V")
        return self

    @property
    def cell_capacity_ah(self) -> float:
        """Capacity of one cell from gross energy and configuration, Ah."""
        return (
            self.gross_energy_j
            / 3600.0
            / (self.cells_series * self.cells_parallel)
            / (self.nominal_voltage_v / self.cells_series)
        )


class Powertrain(Frozen):
    """Limits of the whole powertrain above the single drive units.

    ``system_power_w``: the combined maximum (mechanical) power the manufacturer publishes (UN R85 / spec
    sheet "system power"). In dual-motor cars it is often below the sum of the axles' machine powers,
    because the pack or the software limits it. ``None`` = not published: no limit beyond the drive units.
    """

    system_power_w: PositiveFloat | None = Field(None, description="combined max mechanical power of all machines")


class Auxiliaries(Frozen):
    """Constant auxiliary load (12 V net, pumps, controllers; HVAC off as in WLTP)."""

    power_w: NonNegativeFloat


class Brakes(Frozen):
    """Regenerative-braking blending limits (friction brakes take the rest)."""

    regen_max_decel_mps2: PositiveFloat = Field(description="deceleration up to which regen is used")
    regen_max_power_w: PositiveFloat = Field(description="battery charge power limit while braking")
    regen_fade_speed_mps: NonNegativeFloat = Field(description="below this speed regen fades to zero")
    liftoff_regen_decel_mps2: NonNegativeFloat = Field(
        default=1.0,
        le=LIFTOFF_REGEN_MAX_MPS2,
        description="deceleration of the lift-off regeneration (accelerator released) at its default "
        "setting; default 1.0 m/s2, the default stage of Mercedes-Benz's recuperation settings",
    )


class RealValues(Frozen):
    """Measured or declared values of the real vehicle (comparison data, not model inputs).

    ``None`` means unknown; these never enter the physics.
    """

    accel_0_100_s: PositiveFloat | None = None
    wltp_consumption_kwh_100km: PositiveFloat | None = None
    wltp_range_km: PositiveFloat | None = None
    ecotest_consumption_kwh_100km: PositiveFloat | None = None
    dc_charge_10_80_min: PositiveFloat | None = None
    trunk_volume_l: PositiveFloat | None = None
    slalom_18m_kmh: PositiveFloat | None = None
    h61_1_mm: PositiveFloat | None = Field(None, description="effective head room, front row (SAE J1100 H61-1)")
    h61_2_mm: PositiveFloat | None = Field(None, description="effective head room, second row (SAE J1100 H61-2)")
    l50_2_mm: PositiveFloat | None = Field(None, description="SgRP couple distance, rows 1-2 (SAE J1100 L50-2)")
    iso3888_2_kmh: PositiveFloat | None = Field(
        None, description="highest passing entry speed of an ISO 3888-2-style lane change (moose test)"
    )
    top_speed_kmh: PositiveFloat | None = None
    price_eur: PositiveFloat | None = None


class TrunkSae(Frozen):
    """Optional SAE J1100 trunk dimensions of the real car, m (package inputs of Rosenberger et al. §2.2.1).

    ``None`` = unknown: the packaging simulation builds the value from its body-type rules. ``wall_share`` /
    ``setback_share`` describe the trunk outline behind the rear seat (rear wall height share of H297-2, top
    setback share of L209-2).
    """

    h252_m: PositiveFloat | None = None
    h297_2_m: PositiveFloat | None = None
    l209_2_m: PositiveFloat | None = None
    w201_m: PositiveFloat | None = None
    wall_share: float | None = Field(default=None, gt=0, le=1)
    setback_share: float | None = Field(default=None, gt=0, le=0.9)


class Vehicle(Frozen):
    """A complete BEV parameter set."""

    id: str = Field(pattern=ID_PATTERN)
    name: str
    model_year: int | None = None
    body_type: BodyType
    dimensions: Dimensions
    mass: MassProperties
    aero: Aerodynamics
    tires: Tires
    drive_units: tuple[DriveUnit, ...] = Field(min_length=1, max_length=2)
    powertrain: Powertrain = Powertrain()
    battery: Battery
    auxiliaries: Auxiliaries
    charging: Charging
    brakes: Brakes
    chassis: Chassis
    max_speed_mps: PositiveFloat = Field(description="electronically limited top speed")
    real: RealValues = RealValues()
    trunk_sae: TrunkSae = TrunkSae()
    estimated: dict[str, str] = Field(default_factory=dict, description="field path -> how it was estimated")
    source: str = ""

    @model_validator(mode="after")
    def _check(self) -> Vehicle:
        axles = [du.axle for du in self.drive_units]
        if len(set(axles)) != len(axles):
            raise ValueError(
                "drive_units: at most one drive unit per axle (accepted: front and/or rear; two or three machines "
                "on one axle are one unit with their summed power and torque)"
            )
        return self

    @property
    def drive(self) -> str:
        """FWD, RWD or AWD from the drive units."""
        axles = {du.axle for du in self.drive_units}
        if len(axles) == 2:
            return "AWD"
        return "FWD" if Axle.FRONT in axles else "RWD"

    def drive_unit(self, axle: Axle) -> DriveUnit | None:
        """The drive unit on ``axle`` or None when that axle is not driven."""
        for du in self.drive_units:
            if du.axle == axle:
                return du
        return None

    def with_changes(
        self,
        changes: dict[str, object],
        note: str | None = None,
        *,
        variant: str | None = None,
        rederive: bool | None = None,
    ) -> Vehicle:
        """Copy with dotted-path changes (``{"mass.curb_mass_kg": 1900}``), re-validated.

        Changed paths are removed from ``estimated`` (they are now given; of a whole section such as
        ``{"aero": ...}``, each value it changes) unless ``note`` is given (then recorded with it). By default (``rederive=None``) a change without ``note`` re-derives the values
        estimated from it as the spec-sheet import would with the new value on the row (test mass, CG height,
        inertias, regen limit, and the sheet's estimates: max motor speed and gear ratio from tyre radius and
        top speed, tyre size from the masses, cell counts, charging powers, ...; see
        :mod:`evbench.params.derived` and :mod:`evbench.params.spec_follow`) except the simple chassis
        estimate; ``rederive=True`` also re-derives that (as reading an edited vehicle file does), ``False``
        nothing. A design step that passes a note sets its dependents itself: a derived value whose rule
        would now give another value is noted as the step's (:mod:`evbench.params.step_notes`), so that the
        vehicle's file reads back to it. Only values still evbench's are
        re-derived; a given value is never overwritten. ``variant`` names the copy: its id becomes
        ``<id>.<variant>``, so that two variants of one car get distinct ids in result tables. Only the
        sub-models the paths and their re-derivation touch are validated again; the others are this
        vehicle's own (validated, frozen) instances, the same values a full validation would give.
        Example: ``car.with_changes({"mass.curb_mass_kg": 2045.0}, variant="heavy")``.
        """
        if not isinstance(changes, Mapping):
            raise TypeError(f"with_changes() takes a dict of dotted paths, got {type(changes).__name__}")
        # the rules left out of the re-derivation (None: no re-derivation); only the sub-models the changes
        # and that re-derivation touch are dumped and validated again, the others are kept as they are
        skip = ("simple chassis",) if rederive is None and note is None else () if rederive else None
        step = note is not None and skip is None  # a design step: its rules' values are noted, not re-derived
        data = derived.editable_data(self, derived.groups_to_edit(changes, skip))
        estimated = dict(self.estimated)
        changed: set[str] = set()
        for path, value in changes.items():
            node, key = path_parent(data, str(path))
            old, node[key] = node[key], value
            canonical = derived.normalise_path(data, path)
            changed.add(canonical)
            if note is None:
                estimated.pop(path, None)
                derived.mark_replaced_given(estimated, canonical, old, value)
            else:
                estimated[canonical if canonical != path else path] = note
        if skip is not None:
            derived.rederive(data, estimated, changed, skip=skip)
            for follow in derived.ESTIMATE_FOLLOWERS:  # the spec-sheet estimates (params.spec_follow)
                follow(self, data, estimated, changed, skip)
        elif step:
            note_step_values(data, estimated, changed, note)
        if variant:
            data["id"] = f"{self.id}.{variant}"
        data["estimated"] = estimated
        try:
            return Vehicle.model_validate(data)
        except ValidationError as exc:
            raise validation_error_to_input_error(exc, f"vehicle {self.id} (changed)") from None


derived.MODELS.update(vehicle=Vehicle, drive_unit=DriveUnit)  # the sections a group note is split over
