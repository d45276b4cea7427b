"""Electric machine and single-speed two-stage gearbox size and mass (seed 004 §3.2).

The machine is scaled from a reference machine of its type with seed 004 eq. 1,
λ = (T_real / T_ref)^(1/3); all active dimensions scale with λ (torque ∝ D² L ∝ λ³, Pries & Hofmann), the
housing keeps its wall thickness. This is the packaging-side fallback: when the powertrain issue's
``evbench.components.machine.scaled`` (powertrain issue) is importable its ``scale_reference`` is used
instead (see :func:`machine_geometry`).

The gearbox follows the usual two-stage parallel-axis layout: stage ratios i1 = i2 = √i, centre distances
from the stage output torque with the empirical rule a = K_A (T_out)^(1/3) (the cube-root law of gear
sizing: a ∝ (T/(σ b/d))^(1/3)); mass ∝ T_out^(2/3). Constants are assumptions stated below.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import defaults as d

# Reference machines (assumption, typical 2020 traction machines): torque, stator outer diameter, active
# (stack + end-winding) length, active mass; the housing adds a wall and end shields.
REFERENCE_MACHINES = {
    "PMSM": {"torque_nm": 250.0, "diameter_m": 0.200, "length_m": 0.170, "active_mass_kg": 30.0},
    "IM": {"torque_nm": 300.0, "diameter_m": 0.230, "length_m": 0.190, "active_mass_kg": 42.0},
    "EESM": {"torque_nm": 250.0, "diameter_m": 0.220, "length_m": 0.185, "active_mass_kg": 36.0},
}
HOUSING_WALL_M = 0.020  # radial housing + cooling jacket
END_SHIELDS_M = 0.060  # both end shields + bearings + resolver, axial
HOUSING_MASS_PER_M2_KG = 60.0  # aluminium housing mass per m^2 of outer surface, assumption
GEAR_CENTRE_K_M = 0.0115  # a = K (T_out [N m])^(1/3), m: ~0.18 m final stage at 4 kN m output, assumption
GEAR_FACE_K_M = 0.0022  # gear face width b = K (T_out)^(1/3): 25-35 mm per stage, assumption
GEARBOX_MASS_K_KG = 0.12  # m = K T_out^(2/3) incl. differential and housing (~23 kg at 2.7 kN m)
INVERTER_MASS_PER_KW_KG = 0.07  # power electronics, assumption (~10 kg at 150 kW)


@dataclass(frozen=True)
class MachineGeometry:
    """Outer size and mass of one scaled machine (cylinder), m and kg."""

    scale_factor: float
    diameter_m: float
    length_m: float
    mass_kg: float
    source: str

    @property
    def volume_m3(self) -> float:
        """Outer cylinder volume, m³."""
        return math.pi / 4.0 * self.diameter_m**2 * self.length_m


@dataclass(frozen=True)
class GearboxGeometry:
    """Single-speed two-stage parallel-axis gearbox: stage ratios, centre distances, size and mass."""

    ratio: float
    stage_ratios: tuple[float, float]
    centre_distances_m: tuple[float, float]
    wheel_diameter_m: float
    width_m: float
    mass_kg: float

    @property
    def axis_offset_m(self) -> float:
        """Distance machine axis -> output (axle) axis along the gear chain, m."""
        return sum(self.centre_distances_m)

    @property
    def length_m(self) -> float:
        """Housing extent along the gear chain: input pinion to output wheel tips plus walls, m."""
        return self.axis_offset_m + self.wheel_diameter_m / 2 + self.pinion_diameter_m / 2 + 2 * d.GEARBOX_HOUSING_M

    @property
    def height_m(self) -> float:
        """Housing extent across the gear chain (output wheel + walls), m."""
        return self.wheel_diameter_m + 2 * d.GEARBOX_HOUSING_M

    @property
    def pinion_diameter_m(self) -> float:
        """Input pinion pitch diameter d1 = 2 a1 / (1 + i1), m."""
        return 2 * self.centre_distances_m[0] / (1 + self.stage_ratios[0])

    @property
    def volume_m3(self) -> float:
        """Bounding-box volume of the gearbox housing, m³."""
        return self.length_m * self.height_m * self.width_m


@dataclass(frozen=True)
class DriveUnitPackage:
    """Machine + gearbox of one axle placed in the vehicle (x rearwards from the front axle, z up from ground)."""

    axle: str
    orientation: str  # "front", "coaxial" or "rear" of the axle
    machine: MachineGeometry
    gearbox: GearboxGeometry
    inverter_mass_kg: float
    x_min_m: float
    x_max_m: float
    z_min_m: float
    z_max_m: float
    machine_centre_xz_m: tuple[float, float]

    @property
    def mass_kg(self) -> float:
        """Machine + gearbox + inverter, kg."""
        return self.machine.mass_kg + self.gearbox.mass_kg + self.inverter_mass_kg


def machine_geometry(motor_type: str, peak_torque_nm: float, layout: str = "central") -> MachineGeometry:
    """Scaled machine size and mass for one machine of ``peak_torque_nm`` (seed 004 eq. 1).

    Uses :func:`evbench.components.machine.scaled.scale_reference` (the powertrain issue's scaling) when
    it is importable, otherwise the local fallback references of this module.
    """
    try:
        from ...components.machine.scaled import scale_reference
    except ImportError:  # pragma: no cover - fallback for a tree without the powertrain scaling
        scale_reference = None
    if scale_reference is not None:
        m = scale_reference(motor_type, peak_torque_nm, layout=layout)
        return MachineGeometry(m.scale_factor, m.outer_diameter_m, m.outer_length_m, m.mass_kg,
                               f"seed 004 eq. 1, {m.reference.name} (components.machine.scaled)")  # fmt: skip
    return fallback_machine_geometry(motor_type, peak_torque_nm)


def fallback_machine_geometry(motor_type: str, peak_torque_nm: float) -> MachineGeometry:
    """Local eq.-1 scaling from :data:`REFERENCE_MACHINES` (used only without ``components.machine.scaled``)."""
    ref = REFERENCE_MACHINES[motor_type]
    lam = (peak_torque_nm / ref["torque_nm"]) ** (1.0 / 3.0)  # seed 004 eq. 1
    dia = lam * ref["diameter_m"] + 2 * HOUSING_WALL_M
    length = lam * ref["length_m"] + END_SHIELDS_M
    surface = math.pi * dia * length + 2 * math.pi / 4 * dia**2
    mass = ref["active_mass_kg"] * lam**3 + HOUSING_MASS_PER_M2_KG * surface
    return MachineGeometry(lam, dia, length, mass, f"seed 004 eq. 1 from the local {motor_type} reference")


def gearbox_geometry(motor_torque_nm: float, ratio: float) -> GearboxGeometry:
    """Two-stage single-speed gearbox for the machine torque and total ratio (ratio > 1)."""
    ratio = max(ratio, 1.0)
    i1 = i2 = math.sqrt(ratio)
    t_mid = motor_torque_nm * i1
    t_out = motor_torque_nm * ratio
    a1 = GEAR_CENTRE_K_M * t_mid ** (1 / 3)
    a2 = GEAR_CENTRE_K_M * t_out ** (1 / 3)
    # output wheel pitch diameter: d2 = 2 a2 i2 / (1 + i2)
    d_wheel = 2 * a2 * i2 / (1 + i2)
    width = GEAR_FACE_K_M * (t_mid ** (1 / 3) + t_out ** (1 / 3)) + 2 * d.GEARBOX_HOUSING_M + 0.04
    mass = GEARBOX_MASS_K_KG * t_out ** (2 / 3)
    return GearboxGeometry(ratio, (i1, i2), (a1, a2), d_wheel, width, mass)


def place_drive_unit(
    axle: str,
    orientation: str,
    axle_x_m: float,
    axle_z_m: float,
    machine: MachineGeometry,
    gearbox: GearboxGeometry,
    inverter_mass_kg: float,
) -> DriveUnitPackage:
    """Place machine + gearbox at an axle; ``orientation`` = machine "front"/"coaxial"/"rear" of the axle."""  # fmt: skip
    r_m = machine.diameter_m / 2
    r_g = gearbox.wheel_diameter_m / 2 + d.GEARBOX_HOUSING_M
    if orientation == "coaxial":
        cx, cz = axle_x_m, axle_z_m
    else:
        sign = -1.0 if orientation == "front" else 1.0
        off = gearbox.axis_offset_m
        cx = axle_x_m + sign * off * math.cos(d.MACHINE_AXIS_ELEVATION_RAD)
        cz = axle_z_m + off * math.sin(d.MACHINE_AXIS_ELEVATION_RAD)
    x_min = min(cx - r_m, axle_x_m - r_g)
    x_max = max(cx + r_m, axle_x_m + r_g)
    z_min = min(cz - r_m, axle_z_m - r_g)
    z_max = max(cz + r_m, axle_z_m + r_g)
    return DriveUnitPackage(axle, orientation, machine, gearbox, inverter_mass_kg, x_min, x_max, z_min, z_max, (cx, cz))
