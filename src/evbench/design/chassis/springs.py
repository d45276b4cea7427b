"""Springs of the chassis adaption (Angerer et al. 2019, eqs. 1-7).

Total body frequency w^2 = (c_f + c_r)/m_s, axle frequencies w_i^2 = c_i/m_s,i, sprung load factor
lam = m_s,f/m_s -> w^2 = lam w_f^2 + (1 - lam) w_r^2 (eq. 4); w_r = i_w w_f (eq. 5). The wheel rate places the
undamped quarter car's body mode (sprung corner mass, unsprung mass, tyre in series) at w_i.
"""

from __future__ import annotations

import math

from ...components import suspension as susp
from ...core.errors import InputError
from ...models.body import MassGeometry
from .targets import AXLES, DesignedValue, DesignTargets, Step


def axle_frequencies_hz(total_hz: float, sprung_front_frac: float, ratio_rear_front: float) -> tuple[float, float]:
    """(f_f, f_r) from the total body frequency, sprung load factor and f_r/f_f (eqs. 4-5), Hz."""
    f_f = total_hz / math.sqrt(sprung_front_frac + (1.0 - sprung_front_frac) * ratio_rear_front**2)
    return f_f, ratio_rear_front * f_f


def total_frequency_hz(f_front_hz: float, f_rear_hz: float, sprung_front_frac: float) -> float:
    """Total body frequency from the axle frequencies (eq. 4), Hz."""
    return math.sqrt(sprung_front_frac * f_front_hz**2 + (1.0 - sprung_front_frac) * f_rear_hz**2)


def wheel_rate_for_body_mode(
    sprung_corner_kg: float, unsprung_kg: float, tire_rate_n_per_m: float, frequency_hz: float
) -> float:
    """Wheel rate k placing the undamped quarter car's body mode at ``frequency_hz``, N/m.

    det([k - m_s w^2, -k], [-k, k + k_t - m_u w^2]) = 0 is linear in k:
    k = m_s w^2 (k_t - m_u w^2) / (k_t - (m_s + m_u) w^2).
    """
    w2 = (2.0 * math.pi * frequency_hz) ** 2
    den = tire_rate_n_per_m - (sprung_corner_kg + unsprung_kg) * w2
    if den <= 0 or tire_rate_n_per_m <= unsprung_kg * w2:
        raise InputError(
            f"body frequency {frequency_hz:.2f} Hz not reachable with a tyre rate of {tire_rate_n_per_m:.0f} N/m",
            field="targets.body_frequency_hz",
        )
    return sprung_corner_kg * w2 * (tire_rate_n_per_m - unsprung_kg * w2) / den


def quarter_car_body_frequency_hz(
    sprung_corner_kg: float, unsprung_kg: float, wheel_rate_n_per_m: float, tire_rate_n_per_m: float
) -> float:
    """Undamped quarter-car body mode, Hz (closed form; used as the design check)."""
    ms, mu, k, kt = sprung_corner_kg, unsprung_kg, wheel_rate_n_per_m, tire_rate_n_per_m
    bq = ms * (k + kt) + mu * k
    disc = math.sqrt(bq * bq - 4 * ms * mu * k * kt)
    return math.sqrt((bq - disc) / (2 * ms * mu)) / (2.0 * math.pi)


def tire_rates_n_per_m(vehicle) -> dict[str, float]:
    """Vertical tyre rate per wheel of each axle, N/m."""
    ch = vehicle.chassis
    return {"front": ch.front.tire_vertical_stiffness_n_per_m, "rear": ch.rear.tire_vertical_stiffness_n_per_m}


def design_springs(g: MassGeometry, tire_rate: dict[str, float], t: DesignTargets) -> tuple[Step, dict[str, float]]:
    """Wheel rates meeting the axle body frequencies (eqs. 1-7); returns the step and the ride rates (N/m)."""
    lam_s = g.sprung_front_frac
    f_ax = dict(zip(AXLES, axle_frequencies_hz(t.body_frequency_hz, lam_s, t.frequency_ratio_rear_front), strict=True))
    step = Step()
    ride: dict[str, float] = {}
    for ax in AXLES:
        corner, mu, kt = g.sprung_axle_kg(ax) / 2, g.unsprung_kg(ax), tire_rate[ax]
        kw = wheel_rate_for_body_mode(corner, mu, kt, f_ax[ax])
        step.changes[f"{ax}.spring_rate_n_per_m"] = kw
        ride[ax] = susp.ride_rate(kw, kt)
        got = quarter_car_body_frequency_hz(corner, mu, kw, kt)
        step.intermediate[f"body_frequency_{ax}_hz"] = got
        met = abs(got / f_ax[ax] - 1) < 1e-6
        step.values.append(
            DesignedValue(
                f"chassis.{ax}.spring_rate_n_per_m",
                kw,
                "N/m",
                f"body frequency {ax}, Hz",
                f_ax[ax],
                got,
                met,
                "eqs. 1-7",
            )
        )
    f_tot = total_frequency_hz(
        step.intermediate["body_frequency_front_hz"], step.intermediate["body_frequency_rear_hz"], lam_s
    )
    step.intermediate["body_frequency_total_hz"] = f_tot
    return step, ride
