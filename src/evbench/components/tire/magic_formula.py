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

from . import indices as K

_EPS = 1e-9


@njit(cache=True, inline="always")
def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, inline="always")
def _sgn(x: float) -> float:
    return 1.0 if x >= 0.0 else -1.0


# --- fast elementary functions for the time-step loops -------------------------------------------------
# Accurate to about one unit in the last place (|error| <= 4.5e-16 rad for atan, <= 4.5e-16 absolute for
# sin/cos; tests/test_tire.py checks them against ``math`` over the whole real line), i.e. not an
# approximation of the physics, only a cheaper evaluation than the libm calls: inlined polynomials
# instead of function calls that the compiler cannot schedule around. They are compiled with FMA
# contraction only (an explicit fastmath set is not inherited from fastmath callers): the Cody-Waite
# range reduction of sin/cos must not be reassociated.
_ATAN_STEPS = 16  # atan(x) = atan(j/16) + atan(u), |u| <= 1/32
_ATAN_TABLE = np.array([math.atan(j / _ATAN_STEPS) for j in range(_ATAN_STEPS + 1)])
_HALF_PI = 0.5 * math.pi
# pi/2 = _PIO2_1 + _PIO2_2 + _PIO2_3 (30 + 30 + 53 significant bits; k * _PIO2_1 and k * _PIO2_2 are
# exact for |k| < 2^23), so the reduced argument is exact to ~1e-30 for |x| <= _SINCOS_MAX
_PIO2_1 = float.fromhex("0x1.921fb54800000p+0")
_PIO2_2 = -float.fromhex("0x1.de973dc800000p-31")
_PIO2_3 = -float.fromhex("0x1.9d9cceba3f91fp-62")
_TWO_OVER_PI = 2.0 / math.pi
_SINCOS_MAX = 1.0e5  # beyond: the libm functions


@njit(cache=True, fastmath={"contract"})
def fast_atan(x: float) -> float:
    """atan(x), rad, to ~1 ulp: table point atan(j/16) plus the odd Taylor series of the remainder
    atan(u) = u - u^3/3 + ... - u^11/11, |u| <= 1/32 (truncation < 3e-18); |x| > 1 via pi/2 - atan(1/|x|)."""
    a = abs(x)
    if a <= 1.0:
        j = int(a * _ATAN_STEPS + 0.5)
        cj = j * (1.0 / _ATAN_STEPS)
        u = (a - cj) / (1.0 + a * cj)  # tan(atan a - atan cj)
        flip = False
    elif a < 1.0e17:
        j = int(_ATAN_STEPS / a + 0.5)
        cj = j * (1.0 / _ATAN_STEPS)
        u = (1.0 - a * cj) / (a + cj)  # tan(atan(1/a) - atan cj)
        flip = True
    else:  # |x| huge, inf or nan
        if x != x:
            return x
        return _HALF_PI if x > 0.0 else -_HALF_PI
    z = u * u
    r = _ATAN_TABLE[j] + (
        u + u * z * (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0 - z * (1.0 / 11.0)))))
    )
    if flip:
        r = _HALF_PI - r
    return r if x >= 0.0 else -r


@njit(cache=True, fastmath={"contract"})
def fast_sincos(x: float) -> tuple[float, float]:
    """(sin x, cos x) to ~1 ulp: Cody-Waite reduction by pi/2 and Taylor series on |r| <= pi/4
    (truncation < 1e-19); |x| > 1e5 and non-finite x via ``math.sin``/``math.cos``."""
    if not abs(x) <= _SINCOS_MAX:
        return math.sin(x), math.cos(x)
    fk = np.floor(x * _TWO_OVER_PI + 0.5)  # x = k pi/2 + r, |r| <= pi/4
    r = ((x - fk * _PIO2_1) - fk * _PIO2_2) - fk * _PIO2_3
    z = r * r
    s = r + r * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0 + z * (
        -1.0 / 39916800.0 + z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)))))))
    )  # fmt: skip
    co = 1.0 - 0.5 * z + z * z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0 + z * (
        1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0)))))))  # fmt: skip
    q = int(fk) & 3  # quadrant: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s)
    odd = (q & 1) != 0
    sn = co if odd else s
    cn = s if odd else co
    return (-sn if (q & 2) != 0 else sn), (-cn if ((q + 1) & 2) != 0 else cn)


@njit(cache=True, inline="always", fastmath=True)
def _mf(b: float, c: float, e: float, x: float) -> float:
    """The Magic Formula shape sin(C atan(Bx - E(Bx - atan Bx))) without the peak factor."""
    bx = b * x
    return math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True, inline="always", fastmath=True)
def _mf_cos(b: float, c: float, e: float, x: float) -> float:
    """cos(C atan(Bx - E(Bx - atan Bx))) (combined-slip weighting functions)."""
    bx = b * x
    return math.cos(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True, error_model="numpy", fastmath=True)
def mf_forces(c, fz_n, kappa, alpha_rad, gamma_rad, vx_mps, mirror, with_moments):
    """Combined-slip Fx, Fy, Mz, Mx, My (N, N m) of tyre ``c`` (coefficient array, :mod:`.indices`), ISO W-axis.

    ``with_moments=False`` skips Mz/Mx/My (returned as 0) for speed in vehicle loops.
    """
    if fz_n <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    sgn_m = -1.0 if mirror else 1.0
    fz = min(fz_n, c[K.FZMAX])
    kappa = _clip(kappa, c[K.KPUMIN], c[K.KPUMAX])
    alpha = _clip(sgn_m * alpha_rad, c[K.ALPMIN], c[K.ALPMAX])
    gamma = _clip(sgn_m * gamma_rad, c[K.CAMMIN], c[K.CAMMAX])
    mf61 = c[K.FITTYP] >= 61.0
    gs = math.sin(gamma) if mf61 else gamma  # gamma* (MF6.1: sin gamma)
    fz0 = c[K.FNOMIN] * c[K.LFZO]  # Fz0' (4.E1)
    dfz = (fz - fz0) / fz0  # (4.E2a)
    dpi = (c[K.INFLPRES] - c[K.NOMPRES]) / c[K.NOMPRES] if mf61 else 0.0  # (4.E2b)
    r0 = c[K.UNLOADED_RADIUS]

    # --- pure longitudinal slip (4.E9-4.E18)
    shx = (c[K.PHX1] + c[K.PHX2] * dfz) * c[K.LHX]
    kx = kappa + shx
    cx = c[K.PCX1] * c[K.LCX]
    mux = (
        (c[K.PDX1] + c[K.PDX2] * dfz)
        * (1.0 + c[K.PPX3] * dpi + c[K.PPX4] * dpi * dpi)
        * (1.0 - c[K.PDX3] * gs * gs)
        * c[K.LMUX]
    )
    dx = mux * fz
    ex = min((c[K.PEX1] + c[K.PEX2] * dfz + c[K.PEX3] * dfz * dfz) * (1.0 - c[K.PEX4] * _sgn(kx)) * c[K.LEX], 1.0)
    kxk = (
        fz
        * (c[K.PKX1] + c[K.PKX2] * dfz)
        * math.exp(c[K.PKX3] * dfz)
        * (1.0 + c[K.PPX1] * dpi + c[K.PPX2] * dpi * dpi)
        * c[K.LKX]
    )
    bx = kxk / (cx * dx + _EPS)
    svx = fz * (c[K.PVX1] + c[K.PVX2] * dfz) * c[K.LVX] * c[K.LMUX]
    fx0 = dx * _mf(bx, cx, ex, kx) + svx

    # --- pure lateral slip (4.E19-4.E30; MF5.2 camber via PHY3/PVY3)
    if mf61:
        kya = (
            c[K.PKY1] * fz0 * (1.0 + c[K.PPY1] * dpi) * (1.0 - c[K.PKY3] * abs(gs))
            * math.sin(c[K.PKY4] * math.atan(fz / ((c[K.PKY2] + c[K.PKY5] * gs * gs) * (1.0 + c[K.PPY2] * dpi) * fz0)))
            * c[K.LKY]
        )  # fmt: skip
        kyg0 = fz * (c[K.PKY6] + c[K.PKY7] * dfz) * (1.0 + c[K.PPY5] * dpi) * c[K.LKYC]
        svyg = fz * (c[K.PVY3] + c[K.PVY4] * dfz) * gs * c[K.LKYC] * c[K.LMUY]
        svy = fz * (c[K.PVY1] + c[K.PVY2] * dfz) * c[K.LVY] * c[K.LMUY] + svyg
        shy = (c[K.PHY1] + c[K.PHY2] * dfz) * c[K.LHY] + (kyg0 * gs - svyg) / (kya + _sgn(kya) * _EPS)
        muy = (
            (c[K.PDY1] + c[K.PDY2] * dfz)
            * (1.0 + c[K.PPY3] * dpi + c[K.PPY4] * dpi * dpi)
            * (1.0 - c[K.PDY3] * gs * gs)
        )
        muy *= c[K.LMUY]
    else:
        gy = gs * c[K.LGAY]
        zeta = fz / (c[K.PKY2] * fz0)
        kya = (
            c[K.PKY1] * fz0 * (2.0 * zeta / (1.0 + zeta * zeta)) * (1.0 - c[K.PKY3] * abs(gy)) * c[K.LKY]
        )  # sin(2 atan)
        svy = fz * ((c[K.PVY1] + c[K.PVY2] * dfz) * c[K.LVY] + (c[K.PVY3] + c[K.PVY4] * dfz) * gy) * c[K.LMUY]
        shy = (c[K.PHY1] + c[K.PHY2] * dfz) * c[K.LHY] + c[K.PHY3] * gy
        muy = (c[K.PDY1] + c[K.PDY2] * dfz) * (1.0 - c[K.PDY3] * gy * gy) * c[K.LMUY]
    ay = alpha + shy
    cy = c[K.PCY1] * c[K.LCY]
    dy = muy * fz
    ey = (
        (c[K.PEY1] + c[K.PEY2] * dfz) * (1.0 + c[K.PEY5] * gs * gs - (c[K.PEY3] + c[K.PEY4] * gs) * _sgn(ay)) * c[K.LEY]
    )
    ey = min(ey, 1.0)
    by = kya / (cy * dy + _EPS)
    fy0 = dy * _mf(by, cy, ey, ay) + svy

    # --- combined slip (4.E50-4.E67)
    bxa = (c[K.RBX1] + c[K.RBX3] * gs * gs) * c[K.LXAL] / math.sqrt(1.0 + (c[K.RBX2] * kappa) ** 2)
    cxa = c[K.RCX1]
    exa = min(c[K.REX1] + c[K.REX2] * dfz, 1.0)
    shxa = c[K.RHX1]
    gxa = _mf_cos(bxa, cxa, exa, alpha + shxa)
    if shxa != 0.0:
        gxa /= _mf_cos(bxa, cxa, exa, shxa)
    fx = gxa * fx0

    byk = (c[K.RBY1] + c[K.RBY4] * gs * gs) * c[K.LYKA] / math.sqrt(1.0 + (c[K.RBY2] * (alpha - c[K.RBY3])) ** 2)
    cyk = c[K.RCY1]
    eyk = min(c[K.REY1] + c[K.REY2] * dfz, 1.0)
    shyk = c[K.RHY1] + c[K.RHY2] * dfz
    gyk = _mf_cos(byk, cyk, eyk, kappa + shyk)
    if shyk != 0.0:
        gyk /= _mf_cos(byk, cyk, eyk, shyk)
    dvyk = muy * fz * (c[K.RVY1] + c[K.RVY2] * dfz + c[K.RVY3] * gs)
    svyk = 0.0
    if dvyk != 0.0:
        svyk = (
            dvyk
            / math.sqrt(1.0 + (c[K.RVY4] * alpha) ** 2)
            * math.sin(c[K.RVY5] * math.atan(c[K.RVY6] * kappa))
            * c[K.LVYKA]
        )
    fy = gyk * fy0 + svyk

    mz = 0.0
    mx = 0.0
    my = 0.0
    if with_moments:
        # --- aligning moment (4.E31-4.E49, combined 4.E71-4.E78)
        gz = gs * c[K.LGAZ]
        sht = c[K.QHZ1] + c[K.QHZ2] * dfz + (c[K.QHZ3] + c[K.QHZ4] * dfz) * gz
        at = alpha + sht
        shf = shy + svy / (kya + _sgn(kya) * _EPS)
        ar = alpha + shf
        bt = (
            (c[K.QBZ1] + c[K.QBZ2] * dfz + c[K.QBZ3] * dfz * dfz)
            * (1.0 + c[K.QBZ4] * gz + c[K.QBZ5] * abs(gz))
            * c[K.LKY]
            / c[K.LMUY]
        )
        ct = c[K.QCZ1]
        if mf61:
            dt = fz * (r0 / fz0) * (c[K.QDZ1] + c[K.QDZ2] * dfz) * (1.0 - c[K.PPZ1] * dpi) * c[K.LTR]
            dt *= 1.0 + c[K.QDZ3] * abs(gz) + c[K.QDZ4] * gz * gz
            dr = fz * r0 * c[K.LMUY] * (
                (c[K.QDZ6] + c[K.QDZ7] * dfz) * c[K.LRES]
                + ((c[K.QDZ8] + c[K.QDZ9] * dfz) * (1.0 + c[K.PPZ2] * dpi) + (c[K.QDZ10] + c[K.QDZ11] * dfz) * abs(gz)) * gz
            )  # fmt: skip
        else:
            dt = (
                fz
                * (c[K.QDZ1] + c[K.QDZ2] * dfz)
                * (1.0 + c[K.QDZ3] * gz + c[K.QDZ4] * gz * gz)
                * (r0 / fz0)
                * c[K.LTR]
            )
            dr = fz * ((c[K.QDZ6] + c[K.QDZ7] * dfz) * c[K.LRES] + (c[K.QDZ8] + c[K.QDZ9] * dfz) * gz) * r0 * c[K.LMUY]
        et = (c[K.QEZ1] + c[K.QEZ2] * dfz + c[K.QEZ3] * dfz * dfz) * (
            1.0 + (c[K.QEZ4] + c[K.QEZ5] * gz) * (2.0 / math.pi) * math.atan(bt * ct * at)
        )
        et = min(et, 1.0)
        br = c[K.QBZ9] * c[K.LKY] / c[K.LMUY] + c[K.QBZ10] * by * cy
        ratio = kxk / (kya + _sgn(kya) * _EPS)
        at_eq = math.sqrt(at * at + (ratio * kappa) ** 2) * _sgn(at)
        ar_eq = math.sqrt(ar * ar + (ratio * kappa) ** 2) * _sgn(ar)
        cos_a = math.cos(alpha)
        trail = dt * _mf_cos(bt, ct, et, at_eq) * cos_a
        mzr = dr * cos_a / math.sqrt(1.0 + (br * ar_eq) ** 2)
        s = r0 * (c[K.SSZ1] + c[K.SSZ2] * (fy / fz0) + (c[K.SSZ3] + c[K.SSZ4] * dfz) * gz) * c[K.LS]
        mz = -trail * (fy - svyk) + mzr + s * fx
        # --- overturning and rolling-resistance moments (PAC2002 simple forms)
        mx = r0 * fz * (c[K.QSX1] * c[K.LVMX] - c[K.QSX2] * gs + c[K.QSX3] * fy / fz0) * c[K.LMX]
        vr = vx_mps / c[K.LONGVL]
        my = (
            -r0
            * fz
            * (c[K.QSY1] + c[K.QSY2] * fx / fz0 + c[K.QSY3] * abs(vr) + c[K.QSY4] * vr**4)
            * c[K.LMY]
            * _sgn(vx_mps)
        )
    return fx, sgn_m * fy, sgn_m * mz, sgn_m * mx, my


@njit(cache=True, inline="always")
def _fsin(x: float) -> float:
    return fast_sincos(x)[0]


@njit(cache=True, inline="always")
def _fcos(x: float) -> float:
    return fast_sincos(x)[1]


@njit(cache=True, error_model="numpy", fastmath=True)
def mf_forces_fast(c, fz_n, kappa, alpha_rad, gamma_rad, mirror, with_mz):
    """Combined-slip (Fx, Fy, Mz) (N, N m) of :func:`mf_forces` for the vehicles' time-step loops.

    The same equations, evaluated faster: first every term that depends on load and camber only, then the
    Magic Formula shapes side by side (independent atan -> atan -> sin/cos chains that the CPU overlaps),
    with :func:`fast_atan`/:func:`fast_sincos`. Equal to :func:`mf_forces` to rounding (tests/test_tire.py:
    <= 1e-9 of the load over a grid of loads, slips, slip angles and cambers of both shipped tyres).
    ``with_mz=False`` skips Mz (returned as 0).
    """
    if fz_n <= 0.0:
        return 0.0, 0.0, 0.0
    sgn_m = -1.0 if mirror else 1.0
    fz = min(fz_n, c[K.FZMAX])
    kappa = _clip(kappa, c[K.KPUMIN], c[K.KPUMAX])
    alpha = _clip(sgn_m * alpha_rad, c[K.ALPMIN], c[K.ALPMAX])
    gamma = _clip(sgn_m * gamma_rad, c[K.CAMMIN], c[K.CAMMAX])
    mf61 = c[K.FITTYP] >= 61.0
    gs = _fsin(gamma) if mf61 else gamma
    fz0 = c[K.FNOMIN] * c[K.LFZO]
    dfz = (fz - fz0) / fz0
    dpi = (c[K.INFLPRES] - c[K.NOMPRES]) / c[K.NOMPRES] if mf61 else 0.0
    r0 = c[K.UNLOADED_RADIUS]

    # --- load/camber terms (equation numbers as in mf_forces)
    shx = (c[K.PHX1] + c[K.PHX2] * dfz) * c[K.LHX]
    kx = kappa + shx
    cx = c[K.PCX1] * c[K.LCX]
    mux = (
        (c[K.PDX1] + c[K.PDX2] * dfz)
        * (1.0 + c[K.PPX3] * dpi + c[K.PPX4] * dpi * dpi)
        * (1.0 - c[K.PDX3] * gs * gs)
        * c[K.LMUX]
    )
    dx = mux * fz
    ex = min((c[K.PEX1] + c[K.PEX2] * dfz + c[K.PEX3] * dfz * dfz) * (1.0 - c[K.PEX4] * _sgn(kx)) * c[K.LEX], 1.0)
    kxk = (
        fz
        * (c[K.PKX1] + c[K.PKX2] * dfz)
        * math.exp(c[K.PKX3] * dfz)
        * (1.0 + c[K.PPX1] * dpi + c[K.PPX2] * dpi * dpi)
        * c[K.LKX]
    )
    bx = kxk / (cx * dx + _EPS)
    svx = fz * (c[K.PVX1] + c[K.PVX2] * dfz) * c[K.LVX] * c[K.LMUX]
    if mf61:
        kya = (
            c[K.PKY1] * fz0 * (1.0 + c[K.PPY1] * dpi) * (1.0 - c[K.PKY3] * abs(gs))
            * _fsin(c[K.PKY4] * fast_atan(fz / ((c[K.PKY2] + c[K.PKY5] * gs * gs) * (1.0 + c[K.PPY2] * dpi) * fz0)))
            * c[K.LKY]
        )  # fmt: skip
        kyg0 = fz * (c[K.PKY6] + c[K.PKY7] * dfz) * (1.0 + c[K.PPY5] * dpi) * c[K.LKYC]
        svyg = fz * (c[K.PVY3] + c[K.PVY4] * dfz) * gs * c[K.LKYC] * c[K.LMUY]
        svy = fz * (c[K.PVY1] + c[K.PVY2] * dfz) * c[K.LVY] * c[K.LMUY] + svyg
        shy = (c[K.PHY1] + c[K.PHY2] * dfz) * c[K.LHY] + (kyg0 * gs - svyg) / (kya + _sgn(kya) * _EPS)
        muy = (
            (c[K.PDY1] + c[K.PDY2] * dfz)
            * (1.0 + c[K.PPY3] * dpi + c[K.PPY4] * dpi * dpi)
            * (1.0 - c[K.PDY3] * gs * gs)
        )
        muy *= c[K.LMUY]
    else:
        gy = gs * c[K.LGAY]
        zeta = fz / (c[K.PKY2] * fz0)
        kya = c[K.PKY1] * fz0 * (2.0 * zeta / (1.0 + zeta * zeta)) * (1.0 - c[K.PKY3] * abs(gy)) * c[K.LKY]
        svy = fz * ((c[K.PVY1] + c[K.PVY2] * dfz) * c[K.LVY] + (c[K.PVY3] + c[K.PVY4] * dfz) * gy) * c[K.LMUY]
        shy = (c[K.PHY1] + c[K.PHY2] * dfz) * c[K.LHY] + c[K.PHY3] * gy
        muy = (c[K.PDY1] + c[K.PDY2] * dfz) * (1.0 - c[K.PDY3] * gy * gy) * c[K.LMUY]
    ay = alpha + shy
    cy = c[K.PCY1] * c[K.LCY]
    dy = muy * fz
    ey = (
        (c[K.PEY1] + c[K.PEY2] * dfz) * (1.0 + c[K.PEY5] * gs * gs - (c[K.PEY3] + c[K.PEY4] * gs) * _sgn(ay)) * c[K.LEY]
    )
    ey = min(ey, 1.0)
    by = kya / (cy * dy + _EPS)
    bxa = (c[K.RBX1] + c[K.RBX3] * gs * gs) * c[K.LXAL] / math.sqrt(1.0 + (c[K.RBX2] * kappa) ** 2)
    cxa = c[K.RCX1]
    exa = min(c[K.REX1] + c[K.REX2] * dfz, 1.0)
    shxa = c[K.RHX1]
    byk = (c[K.RBY1] + c[K.RBY4] * gs * gs) * c[K.LYKA] / math.sqrt(1.0 + (c[K.RBY2] * (alpha - c[K.RBY3])) ** 2)
    cyk = c[K.RCY1]
    eyk = min(c[K.REY1] + c[K.REY2] * dfz, 1.0)
    shyk = c[K.RHY1] + c[K.RHY2] * dfz

    # aligning-moment terms that do not need the forces (their shapes join the force shapes below)
    gz = 0.0
    dt = 0.0
    dr = 0.0
    ct = 0.0
    br = 0.0
    ar_eq = 0.0
    ut = 0.0
    et0 = 0.0
    t_e = 0.0
    tt = 0.0
    cos_a = 1.0
    if with_mz:
        gz = gs * c[K.LGAZ]
        sht = c[K.QHZ1] + c[K.QHZ2] * dfz + (c[K.QHZ3] + c[K.QHZ4] * dfz) * gz
        at = alpha + sht
        shf = shy + svy / (kya + _sgn(kya) * _EPS)
        ar = alpha + shf
        bt = (
            (c[K.QBZ1] + c[K.QBZ2] * dfz + c[K.QBZ3] * dfz * dfz)
            * (1.0 + c[K.QBZ4] * gz + c[K.QBZ5] * abs(gz))
            * c[K.LKY]
            / c[K.LMUY]
        )
        ct = c[K.QCZ1]
        if mf61:
            dt = fz * (r0 / fz0) * (c[K.QDZ1] + c[K.QDZ2] * dfz) * (1.0 - c[K.PPZ1] * dpi) * c[K.LTR]
            dt *= 1.0 + c[K.QDZ3] * abs(gz) + c[K.QDZ4] * gz * gz
            dr = fz * r0 * c[K.LMUY] * (
                (c[K.QDZ6] + c[K.QDZ7] * dfz) * c[K.LRES]
                + ((c[K.QDZ8] + c[K.QDZ9] * dfz) * (1.0 + c[K.PPZ2] * dpi) + (c[K.QDZ10] + c[K.QDZ11] * dfz) * abs(gz)) * gz
            )  # fmt: skip
        else:
            dt = (
                fz
                * (c[K.QDZ1] + c[K.QDZ2] * dfz)
                * (1.0 + c[K.QDZ3] * gz + c[K.QDZ4] * gz * gz)
                * (r0 / fz0)
                * c[K.LTR]
            )
            dr = fz * ((c[K.QDZ6] + c[K.QDZ7] * dfz) * c[K.LRES] + (c[K.QDZ8] + c[K.QDZ9] * dfz) * gz) * r0 * c[K.LMUY]
        ratio = kxk / (kya + _sgn(kya) * _EPS)
        at_eq = math.sqrt(at * at + (ratio * kappa) ** 2) * _sgn(at)
        ar_eq = math.sqrt(ar * ar + (ratio * kappa) ** 2) * _sgn(ar)
        br = c[K.QBZ9] * c[K.LKY] / c[K.LMUY] + c[K.QBZ10] * by * cy
        ut = bt * at_eq
        et0 = c[K.QEZ1] + c[K.QEZ2] * dfz + c[K.QEZ3] * dfz * dfz
        t_e = fast_atan(bt * ct * at)  # for E_t
        tt = fast_atan(ut)  # inner atan of the trail shape
        cos_a = _fcos(alpha)

    # --- the four shapes side by side: Fx0, Fy0 (sin), G_xa, G_yk (cos), x -> Bx -> atan -> atan -> sin/cos
    ux = bx * kx
    uy = by * ay
    uxa = bxa * (alpha + shxa)
    uyk = byk * (kappa + shyk)
    tx = fast_atan(ux)
    ty = fast_atan(uy)
    txa = fast_atan(uxa)
    tyk = fast_atan(uyk)
    tx = fast_atan(ux - ex * (ux - tx))
    ty = fast_atan(uy - ey * (uy - ty))
    txa = fast_atan(uxa - exa * (uxa - txa))
    tyk = fast_atan(uyk - eyk * (uyk - tyk))
    fx0 = dx * _fsin(cx * tx) + svx
    fy0 = dy * _fsin(cy * ty) + svy
    gxa = _fcos(cxa * txa)
    gyk = _fcos(cyk * tyk)
    if shxa != 0.0:
        u = bxa * shxa
        gxa /= _fcos(cxa * fast_atan(u - exa * (u - fast_atan(u))))
    if shyk != 0.0:
        u = byk * shyk
        gyk /= _fcos(cyk * fast_atan(u - eyk * (u - fast_atan(u))))
    fx = gxa * fx0
    dvyk = muy * fz * (c[K.RVY1] + c[K.RVY2] * dfz + c[K.RVY3] * gs)
    svyk = 0.0
    if dvyk != 0.0:
        svyk = (
            dvyk
            / math.sqrt(1.0 + (c[K.RVY4] * alpha) ** 2)
            * _fsin(c[K.RVY5] * fast_atan(c[K.RVY6] * kappa))
            * c[K.LVYKA]
        )
    fy = gyk * fy0 + svyk

    mz = 0.0
    if with_mz:
        et = min(et0 * (1.0 + (c[K.QEZ4] + c[K.QEZ5] * gz) * (2.0 / math.pi) * t_e), 1.0)
        trail = dt * _fcos(ct * fast_atan(ut - et * (ut - tt))) * cos_a
        mzr = dr * cos_a / math.sqrt(1.0 + (br * ar_eq) ** 2)
        s = r0 * (c[K.SSZ1] + c[K.SSZ2] * (fy / fz0) + (c[K.SSZ3] + c[K.SSZ4] * dfz) * gz) * c[K.LS]
        mz = -trail * (fy - svyk) + mzr + s * fx
    return fx, sgn_m * fy, sgn_m * mz


@njit(cache=True)
def cornering_stiffness(c, fz_n):
    """Cornering stiffness K_ya = -dFy/dalpha at zero slip and camber (N/rad, positive), MF 5.2/6.1."""
    fz0 = c[K.FNOMIN] * c[K.LFZO]
    if c[K.FITTYP] >= 61.0:
        dpi = (c[K.INFLPRES] - c[K.NOMPRES]) / c[K.NOMPRES]
        k = (
            c[K.PKY1]
            * fz0
            * (1.0 + c[K.PPY1] * dpi)
            * math.sin(c[K.PKY4] * math.atan(fz_n / (c[K.PKY2] * (1.0 + c[K.PPY2] * dpi) * fz0)))
        )
    else:
        k = c[K.PKY1] * fz0 * math.sin(2.0 * math.atan(fz_n / (c[K.PKY2] * fz0)))
    return -k * c[K.LKY]


@njit(cache=True)
def slip_stiffness(c, fz_n):
    """Longitudinal slip stiffness K_xk = dFx/dkappa at zero slip (N per unit slip)."""
    fz0 = c[K.FNOMIN] * c[K.LFZO]
    dfz = (fz_n - fz0) / fz0
    dpi = (c[K.INFLPRES] - c[K.NOMPRES]) / c[K.NOMPRES] if c[K.FITTYP] >= 61.0 else 0.0
    return (
        fz_n
        * (c[K.PKX1] + c[K.PKX2] * dfz)
        * math.exp(c[K.PKX3] * dfz)
        * (1.0 + c[K.PPX1] * dpi + c[K.PPX2] * dpi**2)
        * c[K.LKX]
    )


@njit(cache=True)
def relaxation_lengths(c, fz_n, gamma_rad):
    """First-order relaxation lengths (sigma_kappa, sigma_alpha), m (PAC2002 PTX/PTY forms).

    sigma_kappa = Fz (PTX1 + PTX2 dFz) exp(-PTX3 dFz) R0/Fz0; sigma_alpha = PTY1 sin(2 atan(Fz/(PTY2 Fz0)))
    (1 - PKY3|gamma|) R0. A floor of 0.05 m keeps the slip states well posed at tiny loads.
    """
    fz = max(fz_n, 1.0)
    fz0 = c[K.FNOMIN] * c[K.LFZO]
    dfz = (fz - fz0) / fz0
    r0 = c[K.UNLOADED_RADIUS]
    s_k = fz * (c[K.PTX1] + c[K.PTX2] * dfz) * math.exp(-c[K.PTX3] * dfz) * (r0 / fz0) * c[K.LSGKP]
    z = fz / (c[K.PTY2] * fz0)
    s_a = c[K.PTY1] * (2.0 * z / (1.0 + z * z)) * (1.0 - c[K.PKY3] * abs(gamma_rad)) * r0 * c[K.LFZO] * c[K.LSGAL]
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
