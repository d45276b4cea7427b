"""Tyre models: ``.tir`` reader, Magic Formula (PAC2002/MF 5.2, MF 6.1/6.2), linear and quadratic tyres.

``load_tire(path_or_name)`` -> :class:`MagicFormulaTire` whose ``forces(fz_n, slip_ratio, slip_angle_rad,
camber_rad=0.0)`` returns Fx, Fy, Mz in the ISO W-axis convention (positive slip angle -> negative Fy).
"""

from __future__ import annotations

from .coefficients import MFCoefficients
from .kernel import LINEAR, MAGIC_FORMULA, QUADRATIC, SimpleTireParams, tire_forces
from .tir import TirData, parse_tir_text, read_tir
from .tire import (
    SHIPPED,
    MagicFormulaTire,
    SimpleTire,
    TireForces,
    default_tire,
    linear_tire,
    load_tire,
    quadratic_tire,
    tires_for_vehicle,
)

__all__ = [
    "LINEAR", "MAGIC_FORMULA", "QUADRATIC", "SHIPPED", "MFCoefficients", "MagicFormulaTire", "SimpleTire",
    "SimpleTireParams", "TirData", "TireForces", "default_tire", "linear_tire", "load_tire", "parse_tir_text",
    "quadratic_tire", "read_tir", "tire_forces", "tires_for_vehicle",
]  # fmt: skip
