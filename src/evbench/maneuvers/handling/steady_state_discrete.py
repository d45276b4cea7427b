"""ISO 4138 constant-speed method with discrete steering-wheel angles: the transient-free variant of the ramp.

ISO 4138 allows the constant-speed test either with a slow continuous steer or with the steering-wheel angle
raised in discrete steps, each held until the car is steady, at lateral-acceleration increments no larger
than 0.5 m/s^2. Here every target acceleration of a grid (``step_lateral_accel_mps2`` apart over the fit
window) is its own run from straight-ahead driving at the test speed with the PI speed driver: the steer
rises in :data:`STEER_RISE_S` after :data:`STRAIGHT_S`, then is held to the end of ``hold_s``. The angle for
the target comes from the linear single-track model and :data:`SECANT_STEPS` proportional corrections
(delta_H *= target / a_y measured). The steady state is the mean of the last
:data:`~evbench.maneuvers.handling.transient.STEADY_S`; a point whose lateral acceleration or yaw rate still
varies there by more than :data:`~evbench.maneuvers.handling.transient.SETTLED_RANGE_SHARE` of its mean (the
project's settled criterion of the step steer) is flagged by a note starting with :data:`NOT_SETTLED`.

Per point: road-wheel angle beyond the kinematic steer L r / v_x (the geometric part of a constant-speed
circle), body roll and sideslip; the gradients are the least-squares slopes over a_y in the fit window,
as the ramp's. The limit is not approached (no maximum lateral acceleration: the ramp measures it).
"""

from __future__ import annotations

import math

import numpy as np

from ...core.units import G_MPS2
from .common import run, speed_constant, steer_table
from .result import HandlingResult, SteadyStateResult
from .transient import SETTLED_RANGE_SHARE, STEADY_S

STRAIGHT_S = 1.0  # straight-ahead driving before the steer rises, s
STEER_RISE_S = 2.0  # duration of the rise to the held angle, s
SECANT_STEPS = 2  # proportional corrections of the angle onto the target acceleration (r15: 2 suffice)
NOT_SETTLED = "not settled"  # the first words of the note on a point that did not settle


def held_point(setup, sw_rad: float, v_mps: float, hold_s: float, name: str = "held"):
    """One held steering-wheel angle ``sw_rad`` (rad) at ``v_mps`` (m/s) for ``hold_s`` (s, from the start):
    (result, steady values over the last :data:`STEADY_S`: a_y m/s^2, road-wheel angle beyond L r / v_x rad,
    road-wheel angle rad, roll rad, sideslip rad, and the largest range of a_y and yaw rate there as a share
    of its mean)."""
    t_held = STRAIGHT_S + STEER_RISE_S
    table = steer_table([0.0, STRAIGHT_S, t_held, hold_s], [0.0, 0.0, sw_rad, sw_rad])
    res = HandlingResult.from_kernel(name, setup, run(setup, hold_s, table, speed_constant(v_mps), v_mps))
    ch = res.channels
    m = ch["time_s"] > ch["time_s"][-1] - STEADY_S
    kinematic = setup.wheelbase_m * ch["yaw_rate_radps"][m] / ch["vx_mps"][m]
    spread = max(
        float(np.ptp(ch[k][m])) / max(abs(float(np.mean(ch[k][m]))), 1e-9)
        for k in ("lateral_accel_mps2", "yaw_rate_radps")
    )
    values = (
        float(ch["lateral_accel_mps2"][m].mean()),
        float((ch["road_wheel_rad"][m] - kinematic).mean()),
        float(ch["road_wheel_rad"][m].mean()),
        float(ch["roll_rad"][m].mean()),
        float(ch["sideslip_rad"][m].mean()),
        spread,
    )
    return res, values


def linear_steer_rad_per_mps2(setup, v_mps: float) -> float:
    """Steering-wheel angle per lateral acceleration (rad per m/s^2) of the linear single-track model at
    ``v_mps`` (m/s), i_s (L / v^2 + |K|): the constant-speed test's first guess (the ramp's end point, the
    discrete angles' start); |K| keeps it above the kinematic steer on a linearly oversteering car."""
    return setup.steering_ratio * (
        setup.wheelbase_m / v_mps**2 + abs(setup.linear_model().understeer_gradient_rad_per_mps2())
    )


def _angle_for(setup, target_mps2: float, v_mps: float, hold_s: float) -> float:
    """Steering-wheel angle (rad) whose held steady state reaches ``target_mps2``: linear single-track
    estimate, then :data:`SECANT_STEPS` proportional corrections."""
    sw = linear_steer_rad_per_mps2(setup, v_mps) * target_mps2
    for _ in range(SECANT_STEPS):
        ay = held_point(setup, sw, v_mps, hold_s)[1][0]
        if not ay > 0.0:  # spun or diverged: keep the estimate, the held run reports it
            break
        sw *= target_mps2 / ay
    return sw


def run_discrete(name: str, setup, v_mps: float, hold_s: float, step_mps2: float, range_mps2) -> SteadyStateResult:
    """The discrete-angle constant-speed test (module doc) over ``range_mps2`` (m/s^2) at ``step_mps2``
    increments; the result carries the last (largest) held run's channels and the points in
    ``extra['curves']`` (a_y, road-wheel angle and the part beyond the kinematic steer, roll, sideslip). The
    angles stop at the first target the car does not hold (spun, or steady more than
    :data:`~evbench.maneuvers.handling.transient.SETTLED_RANGE_SHARE` below it: the car's limit), which a
    note names; the gradients are those of the points held before it."""
    targets = np.arange(range_mps2[0], range_mps2[1] + 1e-9, step_mps2)
    points, res, last_held, unsettled, stopped = [], None, None, [], ""
    for target in targets:
        sw = _angle_for(setup, float(target), v_mps, hold_s)
        res, values = held_point(setup, sw, v_mps, hold_s, name)
        if not res.ok:
            stopped = f"the angle for {target:.2f} m/s^2: {res.message} at {res.failed_at_s:.2f} s"
            break
        if values[0] < (1.0 - SETTLED_RANGE_SHARE) * target:
            stopped = f"{target:.2f} m/s^2 not reached: {values[0]:.2f} m/s^2 held (the car's limit)"
            break
        points.append(values[:5])
        last_held = res
        if values[5] > SETTLED_RANGE_SHARE:
            unsettled.append(f"{values[0]:.2f} m/s^2 ({100 * values[5]:.1f} %)")
    held = f"discrete steer: {len(points)} of {targets.size} angles held"
    if stopped:
        stopped = f"{held}; stopped at {stopped}"
    if len(points) < 3:
        res = res.as_kind(SteadyStateResult)
        res.set_metric("held_points", float(len(points)))
        res.clear_failure()  # the test's failure, the run that stopped it named in the message
        res.fail(f"{stopped or held}: fewer than 3 points in the linear range {tuple(range_mps2)} m/s^2", hold_s)
        return res
    res = last_held.as_kind(SteadyStateResult)
    res.set_metric("held_points", float(len(points)))
    if stopped:
        res.notes.append(stopped)
    ay, excess, delta, roll, beta = (np.array(c) for c in zip(*points, strict=True))
    conv = math.degrees(1.0) * G_MPS2
    res.set_metric("understeer_gradient_deg_per_g", float(np.polyfit(ay, excess, 1)[0]) * conv)
    res.set_metric("roll_gradient_deg_per_g", float(np.polyfit(ay, roll, 1)[0]) * conv)
    res.set_metric("sideslip_gradient_deg_per_g", float(np.polyfit(ay, beta, 1)[0]) * conv)
    res.extra["curves"] = {
        "ay_mps2": ay, "road_wheel_rad": delta, "road_wheel_beyond_kinematic_rad": excess, "roll_rad": roll,
        "sideslip_rad": beta,
    }  # fmt: skip
    res.extra["linear_range_mps2"] = tuple(range_mps2)
    res.notes.append(
        f"discrete steer: {ay.size} angles held {hold_s:g} s each (steady state: the last {STEADY_S:g} s), "
        "road-wheel angle beyond the kinematic steer L r / v_x; no maximum lateral acceleration (linear range only)"
    )
    if unsettled:
        res.notes.append(
            f"{NOT_SETTLED}: lateral acceleration or yaw rate varies in the last {STEADY_S:g} s by more than "
            f"{100 * SETTLED_RANGE_SHARE:g} % at " + ", ".join(unsettled) + " (a longer hold_s)"
        )
    return res
