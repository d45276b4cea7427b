"""Roll centres and anti-roll bars of the chassis adaption (Angerer et al. 2019, §3.5, eqs. 16-27).

Roll moment about the roll axis M_s = m_s a_y (h_s - h_RC) (eqs. 16-17); tyre roll stiffness k_t t^2/2 reduced
by (h_s - h_RC)/h_s (eq. 18); axle suspension roll stiffness k_w t^2/2 + c_ARB (eq. 19) in series with the tyre
(eq. 20); moment balance with the gravity term -> c_f + c_r = m_s (h_s - h_RC) (1/grad + g) (eq. 24). Front/rear
bar split i_ARB = c_ARB,f / c_ARB,r = 4 - 30 (lam - 0.5) for lam >= 0.5, 4 - 50 (lam - 0.5) below (eq. 25),
floored at 1; lam is the static front axle load fraction (the mass term of eq. 26 is not recoverable).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from ...components import suspension as susp
from ...core.errors import InputError
from ...core.units import G_MPS2
from ...models.body import MassGeometry
from ...models.roll import series
from .targets import AXLES, DesignedValue, DesignTargets, Step


def arb_ratio(front_load_frac: float, t: DesignTargets) -> float:
    """Front/rear anti-roll bar stiffness ratio from the static front load fraction (eq. 25)."""
    d = front_load_frac - 0.5
    slope = t.arb_ratio_slope_front_heavy if d >= 0 else t.arb_ratio_slope_rear_heavy
    return max(t.arb_ratio_min, t.arb_ratio_balanced - slope * d)


def design_roll_centres(t: DesignTargets) -> Step:
    """Both roll centres at the target height (§3.5)."""
    h_rc = t.roll_center_height_m
    step = Step()
    for ax in AXLES:
        step.changes[f"{ax}.roll_center_height_m"] = h_rc
        step.values.append(
            DesignedValue(
                f"chassis.{ax}.roll_center_height_m", h_rc, "m", "roll centre height, m", h_rc, h_rc, True, "§3.5"
            )
        )
    return step


def roll_arm_m(g: MassGeometry, t: DesignTargets, vehicle_id: str | None = None) -> float:
    """Sprung CG height above the roll centres, m; raises when it is not above them (by > 50 mm)."""
    arm = g.sprung_cg_height_m - t.roll_center_height_m
    if arm <= 0.05:
        raise InputError(
            f"sprung CG {g.sprung_cg_height_m:.3f} m is not above the roll centres {t.roll_center_height_m:.3f} m",
            source=vehicle_id,
            field="mass.cg_height_m",
        )
    return arm


def _front_bar(total, c_req: float, c_tyre: dict[str, float], messages: list[str]) -> float:
    """Front bar stiffness at which the series axle roll stiffnesses sum to ``c_req`` (N m/rad)."""
    if total(0.0) >= c_req:
        messages.append("springs alone are stiffer in roll than the roll-gradient target: no anti-roll bars")
        return 0.0
    if c_tyre["front"] + c_tyre["rear"] <= c_req:
        messages.append("tyre roll compliance alone exceeds the roll-gradient target: bars at their limit")
        return 50.0 * c_req
    hi = c_req
    while total(hi) < c_req:
        hi *= 2.0
    return brentq(lambda x: total(x) - c_req, 0.0, hi, xtol=1e-6, rtol=1e-12)


def design_anti_roll_bars(
    g: MassGeometry, springs: dict[str, float], tire_rate: dict[str, float], t: DesignTargets, arm: float
) -> tuple[Step, float]:
    """Bars meeting the roll-gradient target with the eq.-25 split; returns the step and the split ratio.

    ``springs``: wheel rate per axle, N/m; ``tire_rate``: vertical tyre rate per wheel, N/m; ``arm``: roll arm, m.
    """
    grad = t.roll_gradient_rad_per_mps2
    c_req = susp.total_roll_stiffness_for_gradient(g.sprung_mass_kg, arm, grad)  # eq. 24
    c_spr = {ax: susp.spring_roll_stiffness(springs[ax], g.track_m(ax)) for ax in AXLES}
    c_tyre = {ax: 0.5 * tire_rate[ax] * g.track_m(ax) ** 2 * arm / g.sprung_cg_height_m for ax in AXLES}
    ratio = arb_ratio(g.front_axle_load_frac, t)  # eq. 25

    def total(c_arb_front: float) -> float:  # eqs. 19-21 with c_ARB,r = c_ARB,f / ratio (eq. 27)
        return series(c_spr["front"] + c_arb_front, c_tyre["front"]) + series(
            c_spr["rear"] + c_arb_front / ratio, c_tyre["rear"]
        )

    step = Step()
    c_arb_f = _front_bar(total, c_req, c_tyre, step.messages)
    step.changes["front.anti_roll_bar_nm_per_rad"] = c_arb_f
    step.changes["rear.anti_roll_bar_nm_per_rad"] = c_arb_f / ratio
    c_got = total(c_arb_f)
    grad_got = susp.roll_gradient(g.sprung_mass_kg, arm, c_got)
    met = abs(grad_got / grad - 1) < 1e-6
    step.intermediate |= {
        "roll_stiffness_required_nm_per_rad": c_req,
        "roll_stiffness_nm_per_rad": c_got,
        "arb_ratio_front_rear": ratio,
        "roll_gradient_deg_per_g": math.degrees(grad_got) * G_MPS2,
    }
    for ax in AXLES:
        step.values.append(
            DesignedValue(
                f"chassis.{ax}.anti_roll_bar_nm_per_rad",
                step.changes[f"{ax}.anti_roll_bar_nm_per_rad"],
                "N m/rad",
                "roll gradient, deg s^2/m",
                t.roll_gradient_deg_s2_per_m,
                math.degrees(grad_got),
                met,
                "eqs. 16-27",
            )
        )
    return step, ratio


def roll_gradient_message(grad_rad_per_mps2: float, t: DesignTargets) -> str:
    """The report message of a missed roll-gradient target."""
    return (
        f"roll gradient {math.degrees(grad_rad_per_mps2):.3f} deg/(m/s^2) instead of {t.roll_gradient_deg_s2_per_m:.3f}"
    )
