"""Generic loss models for PMSM, IM and EESM, scaled to a machine's peak torque, power and max speed.

A reasonable, documented stand-in until a scaled reference machine or an IPM dq model is used.
Losses are normalised on the peak power P and on t = |T|/T_peak, s = omega/omega_max:

    P_loss / P = a_cu t^2 + a_fe s^1.5 (0.3 + 0.7 t) + a_mech s^2 + a_0 + a_fw max(0, w/w_base - 1)^2 t
               + a_ex t   (EESM rotor excitation)

Coefficients (assumption, chosen so that peak efficiencies are ~96 % PMSM, ~94 % IM, ~95 % EESM,
typical of 2020 traction machines; Rosenberger et al. (§2.2.3) use three such type-specific maps).
"""

from __future__ import annotations

import numpy as np

from .maps import STANDARD_SPEED_POINTS, STANDARD_TORQUE_POINTS, MachineMap

COEFFICIENTS = {
    # a_cu, a_fe, a_mech, a_0, a_fw, a_ex
    "PMSM": (0.090, 0.033, 0.0066, 0.0025, 0.0165, 0.0),
    "IM": (0.187, 0.031, 0.0088, 0.0088, 0.0088, 0.0),
    "EESM": (0.105, 0.030, 0.0076, 0.0028, 0.0076, 0.023),
}


def generic_map(
    motor_type: str,
    peak_torque_nm: float,
    peak_power_w: float,
    max_speed_radps: float,
    n_speed: int = STANDARD_SPEED_POINTS,
    n_torque: int = STANDARD_TORQUE_POINTS,
) -> MachineMap:
    """Generic map of one machine type scaled to its peak torque, power and max speed."""
    a_cu, a_fe, a_mech, a_0, a_fw, a_ex = COEFFICIENTS[str(motor_type)]
    s = np.linspace(0.0, max_speed_radps, n_speed)
    t = np.linspace(-peak_torque_nm, peak_torque_nm, n_torque)
    S, T = np.meshgrid(s, t, indexing="ij")
    w_base = peak_power_w / peak_torque_nm
    tn = np.abs(T) / peak_torque_nm
    sn = S / max_speed_radps
    fw = np.maximum(S / w_base - 1.0, 0.0) ** 2
    loss = peak_power_w * (
        a_cu * tn**2 + a_fe * sn**1.5 * (0.3 + 0.7 * tn) + a_mech * sn**2 + a_0 + a_fw * fw * tn + a_ex * tn
    )
    tmax = np.minimum(peak_torque_nm, peak_power_w / np.maximum(s, 1e-9))
    return MachineMap(s, t, loss, tmax, -tmax, f"generic {motor_type} (evbench.components.machine.generic)")
