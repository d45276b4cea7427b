"""Understeer budget of a chassis: the linear understeer gradient split into its terms (Gillespie 1992, ch. 6;
Bundorf and Leffert 1976, "cornering compliances").

The terms the models contain are measured on the quasi-static design model
(:func:`evbench.models.quasi_static.steady_state_cornering`) by switching them on one after the other, on
the same lateral-acceleration grid and with the same least-squares slope (0.5-4 m/s^2):

1. ``axle_loads_and_tyres``: static axle loads and the tyres' cornering stiffness at those loads
   (Gillespie's W_f/C_f - W_r/C_r);
2. ``load_transfer``: the same with the wheel loads of the roll-stiffness split, roll centres and
   unsprung masses (the tyres' load sensitivity turns the transfer into understeer or oversteer);
3. ``camber``: camber to ground = body roll + kinematic camber gain on the suspension travel;
4. ``aligning_moments``: the tyres' aligning moments in the yaw balance (they move side force to the front);
5. ``rolling_resistance``: the yaw moment of the rolling resistance under lateral load transfer (the outer
   wheels drag more);
6. ``roll_steer``: toe change per suspension travel.

The sum of 1-6 equals the design model's gradient (checked by a test). With ``speed_kmh`` (the ISO 4138
constant-speed test, 100 km/h: :data:`evbench.models.quasi_static_speed.ISO_4138_SPEED_KMH`) every term is
evaluated at that speed instead of on the 100 m circle, with exact angles, and three more follow
(:mod:`evbench.models.quasi_static_speed`):

7. ``sideslip_pitch``: the load transfer m h a_x / L from the sideslip's forward acceleration a_x = -r v_y;
8. ``steered_wheel_forces``: the front wheels' side and drive forces turned by the steer angle;
9. ``drive_slip``: the combined slip of the wheels' longitudinal forces (drive and rolling resistance).

That is the condition the double track's test is run at; the design model's own condition (the chassis
adaption's, after Angerer et al. 2019) stays the circle. Terms the models do not contain are
given as closed forms beside them, with the coefficient stated by the caller:

* ``sat_compliance_steer``: each wheel steers by c_at M_z, where M_z is its aligning moment (Bundorf and
  Leffert's "SAT compliance steer"); front wheels steer out of the turn (understeer), rear wheels steer with
  their velocity (oversteer): term = c_at (dM_z,f/da_y - dM_z,r/da_y) per wheel;
* ``lateral_force_steer_needed``: the front lateral-force compliance steer (rad per N of side force on one
  wheel) that would bring the gradient to a given value, term = c_F F_yf,wheel/a_y.

All gradients in rad per m/s^2; :func:`budget_deg_per_g` converts.
"""

from __future__ import annotations

import math

import numpy as np

from ...core.units import G_MPS2, KMH_PER_MPS
from ...models import quasi_static as qs
from ...models import quasi_static_speed as qss
from ...models.body import MassGeometry

TERMS = ("axle_loads_and_tyres", *qs.TERMS)
TEST_TERMS = (*TERMS, *qss.SECOND_ORDER_TERMS)  # at the test speed
_AY = np.arange(qs.LINEAR_RANGE_START_MPS2, qs.LINEAR_RANGE_MPS2 + 1e-9, 0.25)


def _slope(y: np.ndarray) -> float:
    return float(np.polyfit(_AY, y, 1)[0])


def understeer_budget(
    vehicle,
    tires=None,
    *,
    sat_compliance_rad_per_nm: float = 0.0,
    target_rad_per_mps2: float | None = None,
    speed_kmh: float | None = None,
) -> dict[str, float]:
    """Terms of the linear understeer gradient of ``vehicle`` (rad per m/s^2, see the module doc).

    ``speed_kmh``: evaluated at the constant-speed test's condition (km/h), with the terms of
    :data:`TEST_TERMS`; None = the design model's circle (:data:`TERMS`).

    ``sat_compliance_rad_per_nm``: toe change per aligning moment on one wheel (rad/(N m)) for the closed-form
    SAT compliance term (0 = not evaluated). ``target_rad_per_mps2``: gradient for which the needed front
    lateral-force compliance steer (rad/N per wheel) is reported as ``lateral_force_steer_needed_rad_per_n``.
    """
    tyre = qs.symmetric_tyres(vehicle, tires)
    g = MassGeometry.from_vehicle(vehicle)
    out: dict[str, float] = {}
    previous = 0.0
    if speed_kmh is not None:
        qs.check_speed(vehicle, speed_kmh, float(_AY[-1]))
    speed = None if speed_kmh is None else speed_kmh / KMH_PER_MPS
    model_terms = qs.TERMS if speed is None else (*qs.TERMS, *qss.SECOND_ORDER_TERMS)
    for n, term in enumerate(TERMS if speed is None else TEST_TERMS):
        st = qs.solve_steady_state(vehicle, tyre, _AY, model_terms[:n], speed_mps=speed)
        alpha, steer = st["alpha"], st["steer_roll"]
        if speed is None:
            total = _slope(alpha["front"] - alpha["rear"] - steer["front"] + steer["rear"])
        else:
            total = _slope(st["delta"] - st["kinematic"])
        out[term] = total - previous
        previous = total
    out["total_modelled"] = previous
    # the axles' slip angle per lateral acceleration (the tyre part of Bundorf and Leffert's compliances)
    out["front_cornering_compliance"] = _slope(alpha["front"])
    out["rear_cornering_compliance"] = _slope(alpha["rear"])
    # closed forms for terms the models lack (aligning moments of one wheel, left turn)
    mz_f, mz_r = abs(0.5 * _slope(st["mz"]["front"])), abs(0.5 * _slope(st["mz"]["rear"]))
    out["sat_compliance_steer"] = sat_compliance_rad_per_nm * (mz_f - mz_r)
    out["front_wheel_mz_nm_per_mps2"], out["rear_wheel_mz_nm_per_mps2"] = mz_f, mz_r
    out["front_wheel_side_force_n_per_mps2"] = 0.5 * g.mass_kg * g.b_m / g.wheelbase_m
    if target_rad_per_mps2 is not None:
        gap = target_rad_per_mps2 - previous - out["sat_compliance_steer"]
        out["lateral_force_steer_needed_rad_per_n"] = gap / out["front_wheel_side_force_n_per_mps2"]
    return out


def budget_deg_per_g(budget: dict[str, float]) -> dict[str, float]:
    """The gradient terms of :func:`understeer_budget` in deg/g (other keys unchanged)."""
    conv = math.degrees(1.0) * G_MPS2
    keys = (
        *TEST_TERMS,
        "total_modelled",
        "sat_compliance_steer",
        "front_cornering_compliance",
        "rear_cornering_compliance",
    )
    return {k: (v * conv if k in keys else v) for k, v in budget.items()}
