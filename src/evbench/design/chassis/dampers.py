"""Dampers of the chassis adaption (Angerer et al. 2019, eqs. 8-15).

D = (d_f + d_r) / (2 sqrt((c_f + c_r) m_s)), D_i = d_i / (2 sqrt(c_i m_s,i)) with D_r = i_D D_f
-> D_f = D sqrt(c m_s) / (sqrt(c_f m_s,f) + i_D sqrt(c_r m_s,r)); c are ride rates. Rebound/compression ratio
k = d_reb/d_comp, mean d = (d_reb + d_comp)/2 -> d_comp = 2 d/(1 + k), d_reb = 2 d k/(1 + k) (eqs. 12-15).
"""

from __future__ import annotations

import math

from ...models.body import MassGeometry
from .targets import AXLES, DesignedValue, DesignTargets, Step


def design_dampers(g: MassGeometry, ride: dict[str, float], t: DesignTargets) -> Step:
    """Bump and rebound damper rates per wheel from the body damping ratio and its rear/front ratio."""
    corner = {ax: g.sprung_axle_kg(ax) / 2 for ax in AXLES}
    c_total = 2 * (ride["front"] + ride["rear"])
    root = {ax: math.sqrt(2 * ride[ax] * 2 * corner[ax]) for ax in AXLES}
    d_front = (
        t.damping_ratio
        * math.sqrt(c_total * g.sprung_mass_kg)
        / (root["front"] + t.damping_ratio_rear_front * root["rear"])
    )
    zeta = {"front": d_front, "rear": t.damping_ratio_rear_front * d_front}
    k = t.rebound_to_compression
    step = Step()
    d_axle = {}
    for ax in AXLES:
        d_mean = 2.0 * zeta[ax] * math.sqrt(ride[ax] * corner[ax])  # per wheel, eqs. 10-11
        d_axle[ax] = 2 * d_mean
        bump = 2 * d_mean / (1 + k)  # eq. 14
        rebound = 2 * d_mean * k / (1 + k)  # eq. 15
        step.changes[f"{ax}.damper_bump_ns_per_m"] = bump
        step.changes[f"{ax}.damper_rebound_ns_per_m"] = rebound
        step.intermediate[f"damping_ratio_{ax}"] = zeta[ax]
        step.values += [
            DesignedValue(
                f"chassis.{ax}.damper_bump_ns_per_m",
                bump,
                "N s/m",
                f"damping ratio {ax}",
                zeta[ax],
                zeta[ax],
                True,
                "eqs. 8-14",
            ),
            DesignedValue(
                f"chassis.{ax}.damper_rebound_ns_per_m",
                rebound,
                "N s/m",
                "rebound/compression",
                k,
                rebound / bump,
                True,
                "eqs. 12-15",
            ),
        ]
    step.intermediate["damping_ratio_total"] = (d_axle["front"] + d_axle["rear"]) / (
        2 * math.sqrt(c_total * g.sprung_mass_kg)
    )  # eq. 8
    return step
