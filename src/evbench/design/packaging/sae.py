"""SAE J1100 dimensional concept, the vehicle coordinate system and the 95th-percentile manikin.

Coordinate system (Rosenberger et al., §2.1.1, ISO 4130): origin in the centre of the front axle, x positive
rearwards, y positive to the right, z positive up. evbench stores vertical positions as heights above the
ground plane (the SAE H-codes are ground-referenced); the ISO 4130 z of a point is
``z_iso = height_above_ground - front_wheel_centre_height`` (:meth:`DimensionalConcept.z_iso_m`).
All values in metres; field names are the SAE J1100 codes with the row number after an underscore
(``h61_1_m`` = H61-1, front row; ``h61_2_m`` = H61-2, second row).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from . import defaults as d

#: SAE J1100 code -> meaning as used by evbench (documentation of every field of the concept)
SAE_CODES: dict[str, str] = {
    "L101": "wheelbase",
    "L103": "overall length",
    "L104": "front overhang",
    "L105": "rear overhang",
    "L113": "front wheel centreline to SgRP-1 (x of the driver's hip point)",
    "L53-1": "SgRP-1 to AHP-1 (heel point), horizontal: front legroom chain",
    "L99-1": "front wheel centreline to AHP-1, horizontal (toe-board space ahead of the heel; evbench usage)",
    "L50-2": "SgRP-1 to SgRP-2, horizontal (couple distance)",
    "L53-2": "SgRP-2 to FRP (second-row heel point), horizontal",
    "L115-2": "rear wheel centreline to SgRP-2, horizontal (regression on L101 and L113)",
    "L209-2": "trunk floor length (seat back to trunk rear wall at floor height)",
    "H100": "overall height",
    "H156": "ground clearance (used as the battery underside)",
    "H5-1": "SgRP-1 height above ground",
    "H5-2": "SgRP-2 height above ground",
    "H30-1": "SgRP-1 above AHP-1 (seat height)",
    "H30-2": "SgRP-2 above FRP (seat height, second row)",
    "H61-1": "effective headroom front: SgRP-1 to headlining along 8 deg + 102 mm",
    "H61-2": "effective headroom second row, same definition",
    "H252": "ground to trunk floor (lowest point of the load floor)",
    "H297-2": "trunk height: trunk floor to shoulder height of the second-row manikin",
    "W103": "overall width (without mirrors)",
    "W20-1": "SgRP-1 lateral offset from the vehicle centreline",
    "W201": "trunk width between the rear damper trims",
}


@dataclass(frozen=True)
class Manikin95:
    """95th-percentile manikin (SAE J826 leg segments, J1052 head/shoulder heights; see ``defaults``)."""

    thigh_m: float = d.MANIKIN95_THIGH_M
    lower_leg_m: float = d.MANIKIN95_LOWER_LEG_M
    ankle_height_m: float = d.MANIKIN95_ANKLE_HEIGHT_M
    knee_angle_rad: float = d.MANIKIN95_KNEE_ANGLE_RAD
    shoulder_height_m: float = d.MANIKIN95_SHOULDER_HEIGHT_M
    head_top_m: float = d.MANIKIN95_HEAD_TOP_M
    elbow_half_width_m: float = d.MANIKIN95_ELBOW_HALF_WIDTH_M
    torso_angle_rad: float = d.SEAT_BACK_ANGLE_RAD

    def hip_to_ankle_m(self) -> float:
        """Hip (SgRP) to ankle distance at the design knee angle (law of cosines), m."""
        a, b = self.thigh_m, self.lower_leg_m
        return math.sqrt(a * a + b * b - 2 * a * b * math.cos(self.knee_angle_rad))

    def legroom_l53_m(self, h30_m: float) -> float:
        """Horizontal SgRP -> heel distance L53 for seat height H30 (heel on the floor), m.

        The leg is a two-link chain hip-knee-ankle at the design knee angle; the ankle sits
        ``ankle_height_m`` above the heel. Raises ValueError if the seat is too high for the leg.
        """
        dz = h30_m - self.ankle_height_m
        reach = self.hip_to_ankle_m()
        if dz >= reach:
            raise ValueError(f"H30 {h30_m:.3f} m exceeds the 95th-percentile leg reach {reach:.3f} m")
        return math.sqrt(reach * reach - dz * dz)

    def knee_point(self, sgrp_xz: tuple[float, float], heel_xz: tuple[float, float]) -> tuple[float, float]:
        """Knee position for hip at ``sgrp_xz`` and heel at ``heel_xz`` (x rearwards, z up), m."""
        hx, hz = sgrp_xz
        ax, az = heel_xz[0], heel_xz[1] + self.ankle_height_m
        dx, dz = ax - hx, az - hz
        dist = math.hypot(dx, dz)
        a, b = self.thigh_m, self.lower_leg_m
        along = (a * a - b * b + dist * dist) / (2 * dist)
        h = math.sqrt(max(a * a - along * along, 0.0))
        ux, uz = dx / dist, dz / dist
        # knee above the hip-ankle line
        kx, kz = hx + along * ux + h * uz, hz + along * uz - h * ux
        if kz < hz + along * uz:
            kx, kz = hx + along * ux - h * uz, hz + along * uz + h * ux
        return kx, kz


@dataclass(frozen=True)
class DimensionalConcept:
    """The SAE J1100 dimensions of a package, m (exterior given, interior computed by the chains)."""

    l101_m: float
    l103_m: float
    l104_m: float
    l105_m: float
    l113_m: float
    l53_1_m: float
    l99_1_m: float
    l50_2_m: float
    l53_2_m: float
    l115_2_m: float
    l209_2_m: float
    h100_m: float
    h156_m: float
    h5_1_m: float
    h5_2_m: float
    h30_1_m: float
    h30_2_m: float
    h61_1_m: float
    h61_2_m: float
    h252_m: float
    h297_2_m: float
    w103_m: float
    w20_1_m: float
    w201_m: float
    front_wheel_centre_height_m: float

    def z_iso_m(self, height_above_ground_m: float) -> float:
        """ISO 4130 z (origin at the front axle centre) of a height above ground, m."""
        return height_above_ground_m - self.front_wheel_centre_height_m

    def length_chain_error_m(self) -> float:
        """L101 + L104 + L105 - L103 (zero when the length chain closes), m."""
        return self.l101_m + self.l104_m + self.l105_m - self.l103_m

    def as_mm(self) -> dict[str, float]:
        """All fields in mm with ``_mm`` keys (for JSON/tables)."""
        return {k.removesuffix("_m") + "_mm": v * 1e3 for k, v in asdict(self).items()}
