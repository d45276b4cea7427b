"""Magic Formula tyre forces (PAC2002 / MF 5.2 and MF 6.1), numba-compiled scalar kernels.

Equations after Pacejka, *Tire and Vehicle Dynamics* (3rd ed., 2012), §4.3.2 (MF 6.1) and the
PAC2002/MF 5.2 property-file documentation; written from the published equations, not from any code.
Sign convention: ISO W-axis (ISO 8855 / TYDEX). Slip angle ``alpha = atan(v_y / |v_x|)`` of the contact
point velocity in wheel axes; slip ratio ``kappa = (omega R_e - v_x) / |v_x|``; inclination ``gamma``
positive when the wheel top leans to the right (−y). With the files' ``PKY1 < 0`` a positive slip angle
gives a negative lateral force, and the aligning moment ``Mz`` is positive for positive ``alpha``.

``mirror=True`` evaluates the tyre mirrored about the wheel x–z plane (a left-side file used on a
right-side wheel): ``Fy(α, γ) -> -Fy(-α, -γ)``, likewise ``Mz`` and ``Mx``.
Assumptions: inputs are clipped to the file's validity ranges (slip, camber, load); ``cos(atan x)`` etc.
are written algebraically for speed; MF 6.1 camber enters as ``sin(gamma)``, MF 5.2 as ``gamma``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_EPS = 1e-9


@njit(cache=True, inline="always")
def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, inline="always")
def _sgn(x: float) -> float:
    return 1.0 if x >= 0.0 else -1.0


@njit(cache=True, inline="always")
def _mf(b: float, c: float, e: float, x: float) -> float:
    """The Magic Formula shape sin(C atan(Bx - E(Bx - atan Bx))) without the peak factor."""
    bx = b * x
    return math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True, inline="always")
def _mf_cos(b: float, c: float, e: float, x: float) -> float:
    bx = b * x
    return math.cos(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True, error_model="numpy")
def mf_forces(c, fz_n, kappa, alpha_rad, gamma_rad, vx_mps, mirror, with_moments):
    """Combined-slip Fx, Fy, Mz, Mx, My (N, N m) of tyre ``c`` (an MFCoefficients tuple), ISO W-axis.

    ``with_moments=False`` skips Mz/Mx/My (returned as 0) for speed in vehicle loops.
    """
    if fz_n <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    sgn_m = -1.0 if mirror else 1.0
    fz = min(fz_n, c.FZMAX)
    kappa = _clip(kappa, c.KPUMIN, c.KPUMAX)
    alpha = _clip(sgn_m * alpha_rad, c.ALPMIN, c.ALPMAX)
    gamma = _clip(sgn_m * gamma_rad, c.CAMMIN, c.CAMMAX)
    mf61 = c.FITTYP >= 61.0
    gs = math.sin(gamma) if mf61 else gamma  # gamma* (MF6.1: sin gamma)
    fz0 = c.FNOMIN * c.LFZO  # Fz0' (4.E1)
    dfz = (fz - fz0) / fz0  # (4.E2a)
    dpi = (c.INFLPRES - c.NOMPRES) / c.NOMPRES if mf61 else 0.0  # (4.E2b)
    r0 = c.UNLOADED_RADIUS

    # --- pure longitudinal slip (4.E9-4.E18)
    shx = (c.PHX1 + c.PHX2 * dfz) * c.LHX
    kx = kappa + shx
    cx = c.PCX1 * c.LCX
    mux = (c.PDX1 + c.PDX2 * dfz) * (1.0 + c.PPX3 * dpi + c.PPX4 * dpi * dpi) * (1.0 - c.PDX3 * gs * gs) * c.LMUX
    dx = mux * fz
    ex = min((c.PEX1 + c.PEX2 * dfz + c.PEX3 * dfz * dfz) * (1.0 - c.PEX4 * _sgn(kx)) * c.LEX, 1.0)
    kxk = fz * (c.PKX1 + c.PKX2 * dfz) * math.exp(c.PKX3 * dfz) * (1.0 + c.PPX1 * dpi + c.PPX2 * dpi * dpi) * c.LKX
    bx = kxk / (cx * dx + _EPS)
    svx = fz * (c.PVX1 + c.PVX2 * dfz) * c.LVX * c.LMUX
    fx0 = dx * _mf(bx, cx, ex, kx) + svx

    # --- pure lateral slip (4.E19-4.E30; MF5.2 camber via PHY3/PVY3)
    if mf61:
        kya = (
            c.PKY1 * fz0 * (1.0 + c.PPY1 * dpi) * (1.0 - c.PKY3 * abs(gs))
            * math.sin(c.PKY4 * math.atan(fz / ((c.PKY2 + c.PKY5 * gs * gs) * (1.0 + c.PPY2 * dpi) * fz0)))
            * c.LKY
        )  # fmt: skip
        kyg0 = fz * (c.PKY6 + c.PKY7 * dfz) * (1.0 + c.PPY5 * dpi) * c.LKYC
        svyg = fz * (c.PVY3 + c.PVY4 * dfz) * gs * c.LKYC * c.LMUY
        svy = fz * (c.PVY1 + c.PVY2 * dfz) * c.LVY * c.LMUY + svyg
        shy = (c.PHY1 + c.PHY2 * dfz) * c.LHY + (kyg0 * gs - svyg) / (kya + _sgn(kya) * _EPS)
        muy = (c.PDY1 + c.PDY2 * dfz) * (1.0 + c.PPY3 * dpi + c.PPY4 * dpi * dpi) * (1.0 - c.PDY3 * gs * gs)
        muy *= c.LMUY
    else:
        gy = gs * c.LGAY
        zeta = fz / (c.PKY2 * fz0)
        kya = c.PKY1 * fz0 * (2.0 * zeta / (1.0 + zeta * zeta)) * (1.0 - c.PKY3 * abs(gy)) * c.LKY  # sin(2 atan)
        svy = fz * ((c.PVY1 + c.PVY2 * dfz) * c.LVY + (c.PVY3 + c.PVY4 * dfz) * gy) * c.LMUY
        shy = (c.PHY1 + c.PHY2 * dfz) * c.LHY + c.PHY3 * gy
        muy = (c.PDY1 + c.PDY2 * dfz) * (1.0 - c.PDY3 * gy * gy) * c.LMUY
    ay = alpha + shy
    cy = c.PCY1 * c.LCY
    dy = muy * fz
    ey = (c.PEY1 + c.PEY2 * dfz) * (1.0 + c.PEY5 * gs * gs - (c.PEY3 + c.PEY4 * gs) * _sgn(ay)) * c.LEY
    ey = min(ey, 1.0)
    by = kya / (cy * dy + _EPS)
    fy0 = dy * _mf(by, cy, ey, ay) + svy

    # --- combined slip (4.E50-4.E67)
    bxa = (c.RBX1 + c.RBX3 * gs * gs) * c.LXAL / math.sqrt(1.0 + (c.RBX2 * kappa) ** 2)
    cxa = c.RCX1
    exa = min(c.REX1 + c.REX2 * dfz, 1.0)
    shxa = c.RHX1
    gxa = _mf_cos(bxa, cxa, exa, alpha + shxa)
    if shxa != 0.0:
        gxa /= _mf_cos(bxa, cxa, exa, shxa)
    fx = gxa * fx0

    byk = (c.RBY1 + c.RBY4 * gs * gs) * c.LYKA / math.sqrt(1.0 + (c.RBY2 * (alpha - c.RBY3)) ** 2)
    cyk = c.RCY1
    eyk = min(c.REY1 + c.REY2 * dfz, 1.0)
    shyk = c.RHY1 + c.RHY2 * dfz
    gyk = _mf_cos(byk, cyk, eyk, kappa + shyk)
    if shyk != 0.0:
        gyk /= _mf_cos(byk, cyk, eyk, shyk)
    dvyk = muy * fz * (c.RVY1 + c.RVY2 * dfz + c.RVY3 * gs)
    svyk = 0.0
    if dvyk != 0.0:
        svyk = dvyk / math.sqrt(1.0 + (c.RVY4 * alpha) ** 2) * math.sin(c.RVY5 * math.atan(c.RVY6 * kappa)) * c.LVYKA
    fy = gyk * fy0 + svyk

    mz = 0.0
    mx = 0.0
    my = 0.0
    if with_moments:
        # --- aligning moment (4.E31-4.E49, combined 4.E71-4.E78)
        gz = gs * c.LGAZ
        sht = c.QHZ1 + c.QHZ2 * dfz + (c.QHZ3 + c.QHZ4 * dfz) * gz
        at = alpha + sht
        shf = shy + svy / (kya + _sgn(kya) * _EPS)
        ar = alpha + shf
        bt = (c.QBZ1 + c.QBZ2 * dfz + c.QBZ3 * dfz * dfz) * (1.0 + c.QBZ4 * gz + c.QBZ5 * abs(gz)) * c.LKY / c.LMUY
        ct = c.QCZ1
        if mf61:
            dt = fz * (r0 / fz0) * (c.QDZ1 + c.QDZ2 * dfz) * (1.0 - c.PPZ1 * dpi) * c.LTR
            dt *= 1.0 + c.QDZ3 * abs(gz) + c.QDZ4 * gz * gz
            dr = fz * r0 * c.LMUY * (
                (c.QDZ6 + c.QDZ7 * dfz) * c.LRES
                + ((c.QDZ8 + c.QDZ9 * dfz) * (1.0 + c.PPZ2 * dpi) + (c.QDZ10 + c.QDZ11 * dfz) * abs(gz)) * gz
            )  # fmt: skip
        else:
            dt = fz * (c.QDZ1 + c.QDZ2 * dfz) * (1.0 + c.QDZ3 * gz + c.QDZ4 * gz * gz) * (r0 / fz0) * c.LTR
            dr = fz * ((c.QDZ6 + c.QDZ7 * dfz) * c.LRES + (c.QDZ8 + c.QDZ9 * dfz) * gz) * r0 * c.LMUY
        et = (c.QEZ1 + c.QEZ2 * dfz + c.QEZ3 * dfz * dfz) * (
            1.0 + (c.QEZ4 + c.QEZ5 * gz) * (2.0 / math.pi) * math.atan(bt * ct * at)
        )
        et = min(et, 1.0)
        br = c.QBZ9 * c.LKY / c.LMUY + c.QBZ10 * by * cy
        ratio = kxk / (kya + _sgn(kya) * _EPS)
        at_eq = math.sqrt(at * at + (ratio * kappa) ** 2) * _sgn(at)
        ar_eq = math.sqrt(ar * ar + (ratio * kappa) ** 2) * _sgn(ar)
        cos_a = math.cos(alpha)
        trail = dt * _mf_cos(bt, ct, et, at_eq) * cos_a
        mzr = dr * cos_a / math.sqrt(1.0 + (br * ar_eq) ** 2)
        s = r0 * (c.SSZ1 + c.SSZ2 * (fy / fz0) + (c.SSZ3 + c.SSZ4 * dfz) * gz) * c.LS
        mz = -trail * (fy - svyk) + mzr + s * fx
        # --- overturning and rolling-resistance moments (PAC2002 simple forms)
        mx = r0 * fz * (c.QSX1 * c.LVMX - c.QSX2 * gs + c.QSX3 * fy / fz0) * c.LMX
        vr = vx_mps / c.LONGVL
        my = -r0 * fz * (c.QSY1 + c.QSY2 * fx / fz0 + c.QSY3 * abs(vr) + c.QSY4 * vr**4) * c.LMY * _sgn(vx_mps)
    return fx, sgn_m * fy, sgn_m * mz, sgn_m * mx, my


@njit(cache=True)
def cornering_stiffness(c, fz_n):
    """Cornering stiffness K_ya = -dFy/dalpha at zero slip and camber (N/rad, positive), MF 5.2/6.1."""
    fz0 = c.FNOMIN * c.LFZO
    if c.FITTYP >= 61.0:
        dpi = (c.INFLPRES - c.NOMPRES) / c.NOMPRES
        k = (
            c.PKY1
            * fz0
            * (1.0 + c.PPY1 * dpi)
            * math.sin(c.PKY4 * math.atan(fz_n / (c.PKY2 * (1.0 + c.PPY2 * dpi) * fz0)))
        )
    else:
        k = c.PKY1 * fz0 * math.sin(2.0 * math.atan(fz_n / (c.PKY2 * fz0)))
    return -k * c.LKY


@njit(cache=True)
def slip_stiffness(c, fz_n):
    """Longitudinal slip stiffness K_xk = dFx/dkappa at zero slip (N per unit slip)."""
    fz0 = c.FNOMIN * c.LFZO
    dfz = (fz_n - fz0) / fz0
    dpi = (c.INFLPRES - c.NOMPRES) / c.NOMPRES if c.FITTYP >= 61.0 else 0.0
    return fz_n * (c.PKX1 + c.PKX2 * dfz) * math.exp(c.PKX3 * dfz) * (1.0 + c.PPX1 * dpi + c.PPX2 * dpi**2) * c.LKX


@njit(cache=True)
def relaxation_lengths(c, fz_n, gamma_rad):
    """First-order relaxation lengths (sigma_kappa, sigma_alpha), m (PAC2002 PTX/PTY forms).

    sigma_kappa = Fz (PTX1 + PTX2 dFz) exp(-PTX3 dFz) R0/Fz0; sigma_alpha = PTY1 sin(2 atan(Fz/(PTY2 Fz0)))
    (1 - PKY3|gamma|) R0. A floor of 0.05 m keeps the slip states well posed at tiny loads.
    """
    fz = max(fz_n, 1.0)
    fz0 = c.FNOMIN * c.LFZO
    dfz = (fz - fz0) / fz0
    r0 = c.UNLOADED_RADIUS
    s_k = fz * (c.PTX1 + c.PTX2 * dfz) * math.exp(-c.PTX3 * dfz) * (r0 / fz0) * c.LSGKP
    z = fz / (c.PTY2 * fz0)
    s_a = c.PTY1 * (2.0 * z / (1.0 + z * z)) * (1.0 - c.PKY3 * abs(gamma_rad)) * r0 * c.LFZO * c.LSGAL
    return max(s_k, 0.05), max(s_a, 0.05)


@njit(cache=True)
def mf_forces_array(c, fz, kappa, alpha, gamma, vx, mirror):
    """Vectorised :func:`mf_forces` over equal-length 1-D arrays; returns an (n, 5) array Fx Fy Mz Mx My."""
    n = fz.shape[0]
    out = np.empty((n, 5))
    for i in range(n):
        r = mf_forces(c, fz[i], kappa[i], alpha[i], gamma[i], vx[i], mirror, True)
        for j in range(5):
            out[i, j] = r[j]
    return out
