"""Camber and toe kinematics of the chassis adaption (Angerer et al. 2019, §3.6, Table 2, eqs. 29-34).

Camber: Table 2 p1 scaled by t_ref/t (the same camber change per roll angle at any track, t_ref = 1.7 m);
static p0 reported (the chassis parameters have no static camber field).

Toe: required extra steer (ku1 - ku2) a_y (eq. 29) from front roll steer delta_kin = p1_toe s_f a_y (eq. 30),
s_f = suspension travel per a_y from the roll (eq. 31: body roll grad a_y, of which the fraction c_f/c_S,f is
suspension deflection) -> p1_toe = (ku2 - ku1)/s_f (eqs. 32-33); ku2 from the single-track model (eq. 34)
with the front axle cornering stiffness multiplied by k_s = 0.94, or (default) from the quasi-static
double-track steady state, whose linear-range gradient is linear in the toe gain.
"""

from __future__ import annotations

import math

from ...models.quasi_static import steady_state_cornering
from ...models.roll import front_roll_travel_per_accel
from ...params.vehicle import Vehicle
from .targets import AXLES, DesignedValue, DesignTargets, Step, UndersteerModel

QUASI_STATIC_ACCELS = tuple(0.5 + 0.25 * i for i in range(15))  # 0.5..4 m/s^2: the linear range


def design_camber(track_m: dict[str, float], t: DesignTargets) -> Step:
    """Camber gain per axle: Table 2 scaled to the track (same camber per body roll as at 1.7 m)."""
    step = Step()
    for ax in AXLES:
        gain_deg = getattr(t, f"camber_gain_{ax}_deg_per_m") * t.reference_track_m / track_m[ax]
        step.changes[f"{ax}.camber_per_travel_rad_per_m"] = math.radians(gain_deg)
        per_roll = gain_deg * track_m[ax] / 2  # camber change per unit body roll (deg/rad): track-independent
        ref = getattr(t, f"camber_gain_{ax}_deg_per_m") * t.reference_track_m / 2
        step.values.append(
            DesignedValue(
                f"chassis.{ax}.camber_per_travel_rad_per_m",
                math.radians(gain_deg),
                "rad/m",
                "camber per roll (Table 2 at 1.7 m), deg/rad",
                ref,
                per_roll,
                abs(per_roll - ref) < 1e-9,
                "§3.6 Table 2",
            )
        )
    step.intermediate["camber_static_front_deg"] = t.camber_static_front_deg
    step.intermediate["camber_static_rear_deg"] = t.camber_static_rear_deg
    return step


def single_track_understeer_gradient(vehicle: Vehicle, ks: float, tires=None) -> float:
    """ku2 of eq. 34: m/l (l_r/(k_s C_f) - l_f/C_r), rad per m/s^2 (axle C at the static loads)."""
    from ...models.single_track import linear_single_track

    lst = linear_single_track(vehicle, tires)
    return (
        lst.mass_kg
        / lst.wheelbase_m
        * (lst.b_m / (ks * lst.cornering_stiffness_front_n_per_rad) - lst.a_m / lst.cornering_stiffness_rear_n_per_rad)
    )


def quasi_static_understeer_gradient(vehicle: Vehicle, tires=None) -> float:
    """Linear-range understeer gradient of the quasi-static double-track steady state, rad per m/s^2."""
    return steady_state_cornering(vehicle, QUASI_STATIC_ACCELS, tires=tires).understeer_gradient_rad_per_mps2


def design_understeer_gradient(vehicle: Vehicle, targets: DesignTargets | None = None, tires=None) -> float:
    """Understeer gradient of ``vehicle`` on the design model of ``targets.understeer_model``, rad s^2/m:
    ku2 (eq. 34) minus the front roll steer, or the quasi-static double-track linear-range slope."""
    t = targets or DesignTargets()
    if t.understeer_model == UndersteerModel.QUASI_STATIC:
        return quasi_static_understeer_gradient(vehicle, tires)
    ku2 = single_track_understeer_gradient(vehicle, t.single_track_correction_ks, tires)
    return ku2 - vehicle.chassis.front.toe_per_travel_rad_per_m * front_roll_travel_per_accel(vehicle)


def front_toe_gain(trial: Vehicle, t: DesignTargets, tires=None) -> tuple[float, float, dict[str, float]]:
    """Front toe gain p1 (rad/m) meeting ku1 on ``trial`` (the designed vehicle with zero toe gains, eqs. 29-34).

    Returns (p1, front travel per lateral acceleration s_f in m per m/s^2, intermediate figures).
    """
    ku2 = single_track_understeer_gradient(trial, t.single_track_correction_ks, tires)  # eq. 34
    s_f = front_roll_travel_per_accel(trial)  # eqs. 30-31
    inter = {"understeer_gradient_single_track_s2_per_m": ku2, "front_travel_per_accel_m_s2_per_m": s_f}
    ku0 = ku2
    if t.understeer_model in (UndersteerModel.QUASI_STATIC, UndersteerModel.DOUBLE_TRACK):
        ku0 = quasi_static_understeer_gradient(trial, tires)
        inter["understeer_gradient_quasi_static_no_toe_s2_per_m"] = ku0
    return (ku0 - t.reference_understeer_gradient_s2_per_m) / s_f, s_f, inter  # eqs. 32-33
