"""Electric machine and single-speed two-stage gearbox size and mass (Rosenberger et al., §3.2).

The machine is the reference machine of its type scaled with Rosenberger et al., eq. 1,
λ = (T_real / T_ref)^(1/3) (:func:`evbench.components.machine.scaled.scale_reference`: the one set of
reference machines).

The gearbox follows the usual two-stage parallel-axis layout: stage ratios i1 = i2 = √i, centre distances
from the stage output torque with the empirical rule a = K_A (T_out)^(1/3) (the cube-root law of gear
sizing: a ∝ (T/(σ b/d))^(1/3)); mass ∝ T_out^(2/3). Constants are assumptions stated below.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from ...components.machine.scaled import scale_reference
from . import defaults as d


class MachineOrientation(StrEnum):
    """Where the machine sits relative to its axle (the gearbox output is on the axle)."""

    FRONT = "front"
    COAXIAL = "coaxial"
    REAR = "rear"


GEAR_CENTRE_K_M = 0.0115  # a = K (T_out [N m])^(1/3), m: ~0.18 m final stage at 4 kN m output, assumption
GEAR_FACE_K_M = 0.0022  # gear face width b = K (T_out)^(1/3): 25-35 mm per stage, assumption
GEARBOX_MASS_K_KG = 0.12  # m = K T_out^(2/3) incl. differential and housing (~23 kg at 2.7 kN m)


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
    orientation: MachineOrientation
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
    """Scaled machine size and mass for one machine of ``peak_torque_nm`` (Rosenberger et al., eq. 1)."""
    m = scale_reference(motor_type, peak_torque_nm, layout=layout)
    return MachineGeometry(
        m.scale_factor,
        m.outer_diameter_m,
        m.outer_length_m,
        m.mass_kg,
        f"Rosenberger et al. eq. 1, {m.reference.name} (components.machine.scaled)",
    )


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
    orientation: MachineOrientation | str,
    axle_x_m: float,
    axle_z_m: float,
    machine: MachineGeometry,
    gearbox: GearboxGeometry,
    inverter_mass_kg: float,
) -> DriveUnitPackage:
    """Place machine + gearbox at an axle; ``orientation``: machine front of, coaxial with or rear of the axle."""
    orientation = MachineOrientation(orientation)
    r_m = machine.diameter_m / 2
    r_g = gearbox.wheel_diameter_m / 2 + d.GEARBOX_HOUSING_M
    if orientation == MachineOrientation.COAXIAL:
        cx, cz = axle_x_m, axle_z_m
    else:
        sign = -1.0 if orientation == MachineOrientation.FRONT else 1.0
        off = gearbox.axis_offset_m
        cx = axle_x_m + sign * off * math.cos(d.MACHINE_AXIS_ELEVATION_RAD)
        cz = axle_z_m + off * math.sin(d.MACHINE_AXIS_ELEVATION_RAD)
    x_min = min(cx - r_m, axle_x_m - r_g)
    x_max = max(cx + r_m, axle_x_m + r_g)
    z_min = min(cz - r_m, axle_z_m - r_g)
    z_max = max(cz + r_m, axle_z_m + r_g)
    return DriveUnitPackage(axle, orientation, machine, gearbox, inverter_mass_kg, x_min, x_max, z_min, z_max, (cx, cz))
