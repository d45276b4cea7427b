"""The chassis adaption (Angerer et al. 2019) under its established module name: the names of
:mod:`evbench.design.chassis`, re-exported (``design_chassis``, ``design_concept``, ``DesignTargets``, ...)."""

from __future__ import annotations

from .chassis.anti_roll_bars import arb_ratio
from .chassis.calibration import CALIBRATION_MAX_RUNS, CALIBRATION_TOLERANCE, calibrate_on_double_track
from .chassis.design import design_chassis, design_concept
from .chassis.kinematics import QUASI_STATIC_ACCELS, design_understeer_gradient, single_track_understeer_gradient
from .chassis.springs import (
    axle_frequencies_hz,
    quarter_car_body_frequency_hz,
    total_frequency_hz,
    wheel_rate_for_body_mode,
)
from .chassis.targets import (
    DESIGNED_NOTE,
    LARGE_ROLL_STEER_RAD_PER_M,
    DesignedValue,
    DesignReport,
    DesignTargets,
    UndersteerModel,
)

__all__ = [
    "CALIBRATION_MAX_RUNS", "CALIBRATION_TOLERANCE", "DESIGNED_NOTE", "LARGE_ROLL_STEER_RAD_PER_M", "QUASI_STATIC_ACCELS",
    "DesignReport", "DesignTargets", "DesignedValue", "UndersteerModel", "arb_ratio", "axle_frequencies_hz",
    "calibrate_on_double_track", "design_chassis", "design_concept", "design_understeer_gradient",
    "quarter_car_body_frequency_hz", "single_track_understeer_gradient", "total_frequency_hz",
    "wheel_rate_for_body_mode",
]
