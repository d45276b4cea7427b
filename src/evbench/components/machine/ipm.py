"""Interior permanent-magnet machine (IPM) dq model, in-wheel motor study, eqs. 1-4 (steady state).

Equations (reconstructed from the physics; the paper's eqs. 1-4 are not legible in the text):

    omega_e = p omega_m                                                (1)
    v_d = R i_d - omega_e L_q i_q                                      (2)
    v_q = R i_q + omega_e (L_d i_d + psi_pm)                           (3)
    T   = 3/2 p (psi_pm i_q + (L_d - L_q) i_d i_q)                     (4)

Limits (amplitude-invariant Park transform): current circle i_d^2 + i_q^2 <= I_max^2 and voltage
ellipse v_d^2 + v_q^2 <= V_max^2 with V_max = m V_dc / sqrt(3) (space-vector modulation, linear range,
m = modulation margin).

Control: for a torque demand the current is taken on the constant-torque curve, parametrised by i_d
(i_q = T / (3/2 p (psi + (L_d - L_q) i_d))). Below base speed the point of least current (MTPA);
above, i_d is moved towards the least-voltage point (MTPV) until the voltage equals V_max (field
weakening). The point is feasible if its current is within the circle. The envelope at each speed is
the largest feasible torque (bisection). Losses: copper 3/2 R |i|^2, iron (k_h omega_e + k_e omega_e^2)
|psi_s|^2 with psi_s the stator flux linkage (hysteresis ~ f B^2, eddy ~ f^2 B^2), mechanical
c_fr omega_m + c_wi omega_m^3. Assumption: L_d, L_q constant (no saturation), iron loss does not change
the current (no core-loss resistance in the dq circuit), sinusoidal machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ...core.arguments import check_finite
from ...core.errors import InputError
from ...core.units import RPM_PER_RADPS
from .maps import STANDARD_SPEED_POINTS, STANDARD_TORQUE_POINTS, MachineMap

SQRT3 = math.sqrt(3.0)
DEFAULT_MODULATION = 0.95  # usable fraction of V_dc/sqrt(3) (linear range with a margin; assumption)
GOLDEN = 0.5 * (math.sqrt(5.0) - 1.0)
N_GOLDEN = 32
N_BISECT = 32


@dataclass(frozen=True)
class IpmParameters:
    """Electrical parameters of one IPM machine (SI; current and voltage are phase amplitudes).

    resistance_ohm: stator phase resistance R_s; ld_h, lq_h: d/q inductances (L_d <= L_q);
    psi_pm_vs: permanent-magnet flux linkage; pole_pairs; current_max_a: I_max (amplitude);
    dc_voltage_v: inverter DC-link voltage; modulation: fraction of V_dc/sqrt(3) usable;
    iron_hyst_ws / iron_eddy_ws2: iron-loss coefficients k_h [W/(rad/s Wb^2)], k_e [W/((rad/s)^2 Wb^2)];
    friction_nms / windage_nms3: mechanical loss c_fr [W/(rad/s)], c_wi [W/(rad/s)^3].
    """

    resistance_ohm: float
    ld_h: float
    lq_h: float
    psi_pm_vs: float
    pole_pairs: int
    current_max_a: float
    dc_voltage_v: float
    modulation: float = DEFAULT_MODULATION
    iron_hyst_ws: float = 0.0
    iron_eddy_ws2: float = 0.0
    friction_nms: float = 0.0
    windage_nms3: float = 0.0

    def __post_init__(self) -> None:
        for name in ("resistance_ohm", "iron_hyst_ws", "iron_eddy_ws2", "friction_nms", "windage_nms3"):
            check_finite(name, getattr(self, name), ">= 0")
        for name in ("ld_h", "lq_h", "psi_pm_vs", "current_max_a", "dc_voltage_v"):
            check_finite(name, getattr(self, name), "> 0")
        if not 1 <= int(self.pole_pairs) <= 32:
            raise InputError(f"pole_pairs = {self.pole_pairs} outside 1-32", field="pole_pairs")
        if not 0.5 <= self.modulation <= 1.0:
            raise InputError(f"modulation = {self.modulation} outside 0.5-1.0", field="modulation")
        if self.ld_h > self.lq_h * (1 + 1e-12):
            raise InputError(
                f"L_d = {self.ld_h * 1e3:.4g} mH > L_q = {self.lq_h * 1e3:.4g} mH: the IPM model needs "
                "L_d <= L_q (reluctance torque with negative i_d); accepted: ld_h <= lq_h",
                field="ld_h",
            )

    @property
    def voltage_max_v(self) -> float:
        """Phase-voltage amplitude limit m V_dc / sqrt(3), V."""
        return self.modulation * self.dc_voltage_v / SQRT3

    @property
    def characteristic_current_a(self) -> float:
        """psi_pm / L_d: the d-current that cancels the magnet flux, A (<= I_max: unlimited speed)."""
        return self.psi_pm_vs / self.ld_h

    @property
    def max_speed_radps(self) -> float:
        """Highest mechanical speed with any torque (R neglected), rad/s; inf if psi/L_d <= I_max."""
        residual = self.psi_pm_vs - self.ld_h * self.current_max_a
        if residual <= 0:
            return math.inf
        return self.voltage_max_v / residual / self.pole_pairs

    def with_dc_voltage(self, dc_voltage_v: float) -> IpmParameters:
        """Copy at another DC-link voltage, V."""
        return IpmParameters(**{**self.__dict__, "dc_voltage_v": float(dc_voltage_v)})

    def _args(self):
        return (
            float(self.resistance_ohm),
            float(self.ld_h),
            float(self.lq_h),
            float(self.psi_pm_vs),
            float(self.pole_pairs),
            float(self.current_max_a),
            float(self.voltage_max_v),
        )

    def _loss_args(self):
        return (float(self.iron_hyst_ws), float(self.iron_eddy_ws2), float(self.friction_nms), float(self.windage_nms3))


@njit(cache=True)
def _iq_for(torque, i_d, ld, lq, psi, p):
    return torque / (1.5 * p * (psi + (ld - lq) * i_d))


@njit(cache=True)
def _current_sq(torque, i_d, ld, lq, psi, p):
    iq = _iq_for(torque, i_d, ld, lq, psi, p)
    return i_d * i_d + iq * iq


@njit(cache=True)
def _voltage_sq(torque, i_d, w_e, r, ld, lq, psi, p):
    iq = _iq_for(torque, i_d, ld, lq, psi, p)
    vd = r * i_d - w_e * lq * iq
    vq = r * iq + w_e * (ld * i_d + psi)
    return vd * vd + vq * vq


@njit(cache=True)
def _golden_min(kind, torque, w_e, r, ld, lq, psi, p, a, b):
    """Minimise current (kind 0) or voltage (kind 1) along the constant-torque curve over i_d in [a, b]."""
    c = b - GOLDEN * (b - a)
    d = a + GOLDEN * (b - a)
    for _ in range(N_GOLDEN):
        if kind == 0:
            fc = _current_sq(torque, c, ld, lq, psi, p)
            fd = _current_sq(torque, d, ld, lq, psi, p)
        else:
            fc = _voltage_sq(torque, c, w_e, r, ld, lq, psi, p)
            fd = _voltage_sq(torque, d, w_e, r, ld, lq, psi, p)
        if fc < fd:
            b = d
        else:
            a = c
        c = b - GOLDEN * (b - a)
        d = a + GOLDEN * (b - a)
    return 0.5 * (a + b)


@njit(cache=True)
def _operating_point(torque, w_m, r, ld, lq, psi, p, i_max, v_max):
    """(feasible, i_d, i_q) of least current for torque at mechanical speed w_m."""
    w_e = p * w_m
    i_lo = -3.0 * max(i_max, psi / ld)  # search range of i_d (<= 0)
    if abs(torque) < 1e-12:
        # no torque: i_d only as much as the voltage needs (field weakening at no load)
        if _voltage_sq(0.0, 0.0, w_e, r, ld, lq, psi, p) <= v_max * v_max:
            return True, 0.0, 0.0
        i_d_mtpv = _golden_min(1, 0.0, w_e, r, ld, lq, psi, p, i_lo, 0.0)
        if _voltage_sq(0.0, i_d_mtpv, w_e, r, ld, lq, psi, p) > v_max * v_max:
            return False, i_d_mtpv, 0.0
        a = i_d_mtpv
        b = 0.0
        for _ in range(N_BISECT):
            m = 0.5 * (a + b)
            if _voltage_sq(0.0, m, w_e, r, ld, lq, psi, p) > v_max * v_max:
                b = m
            else:
                a = m
        return abs(a) <= i_max, a, 0.0
    # MTPA point (least current on the constant-torque curve)
    if ld == lq:
        i_d = 0.0
    else:
        i_d = _golden_min(0, torque, w_e, r, ld, lq, psi, p, i_lo, 0.0)
    if _voltage_sq(torque, i_d, w_e, r, ld, lq, psi, p) > v_max * v_max:
        # field weakening: move towards MTPV until |v| = V_max
        i_d_mtpv = _golden_min(1, torque, w_e, r, ld, lq, psi, p, i_lo, i_d)
        if _voltage_sq(torque, i_d_mtpv, w_e, r, ld, lq, psi, p) > v_max * v_max:
            return False, i_d_mtpv, _iq_for(torque, i_d_mtpv, ld, lq, psi, p)
        a = i_d_mtpv  # voltage ok
        b = i_d  # voltage too high
        for _ in range(N_BISECT):
            m = 0.5 * (a + b)
            if _voltage_sq(torque, m, w_e, r, ld, lq, psi, p) > v_max * v_max:
                b = m
            else:
                a = m
        i_d = a
    iq = _iq_for(torque, i_d, ld, lq, psi, p)
    feasible = i_d * i_d + iq * iq <= i_max * i_max * (1.0 + 1e-9)
    return feasible, i_d, iq


@njit(cache=True)
def _mtpa_torque_at_current(i_s, ld, lq, psi, p):
    """Largest torque at current amplitude i_s (closed-form MTPA angle), N m."""
    dl = ld - lq
    if abs(dl) < 1e-15:
        i_d = 0.0
    else:
        i_d = (math.sqrt(psi * psi + 8.0 * dl * dl * i_s * i_s) - psi) / (4.0 * dl)
        if i_d > 0.0:
            i_d = 0.0
        if -i_d > i_s:
            i_d = -i_s
    iq = math.sqrt(max(i_s * i_s - i_d * i_d, 0.0))
    return 1.5 * p * (psi * iq + dl * i_d * iq)


@njit(cache=True)
def _envelope(speeds, r, ld, lq, psi, p, i_max, v_max, sign, out):
    t_cap = _mtpa_torque_at_current(i_max, ld, lq, psi, p)
    for k in range(speeds.shape[0]):
        w = speeds[k]
        ok, _, _ = _operating_point(sign * t_cap, w, r, ld, lq, psi, p, i_max, v_max)
        if ok:
            out[k] = sign * t_cap
            continue
        lo = 0.0
        hi = t_cap
        ok0, _, _ = _operating_point(0.0, w, r, ld, lq, psi, p, i_max, v_max)
        if not ok0:
            out[k] = 0.0
            continue
        for _ in range(N_BISECT):
            m = 0.5 * (lo + hi)
            okm, _, _ = _operating_point(sign * m, w, r, ld, lq, psi, p, i_max, v_max)
            if okm:
                lo = m
            else:
                hi = m
        out[k] = sign * lo


@njit(cache=True)
def _loss_of(w_m, i_d, i_q, r, ld, lq, psi, p, kh, ke, cfr, cwi):
    w_e = p * w_m
    psi_d = ld * i_d + psi
    psi_q = lq * i_q
    psi_sq = psi_d * psi_d + psi_q * psi_q
    return 1.5 * r * (i_d * i_d + i_q * i_q) + (kh * w_e + ke * w_e * w_e) * psi_sq + cfr * w_m + cwi * w_m * w_m * w_m


@njit(cache=True)
def _loss_grid(speeds, torques, tmax, tmin, r, ld, lq, psi, p, i_max, v_max, kh, ke, cfr, cwi, out, feasible):
    for a in range(speeds.shape[0]):
        w = speeds[a]
        for b in range(torques.shape[0]):
            t = torques[b]
            t_env = tmax[a] if t >= 0.0 else tmin[a]
            scale = 1.0
            if abs(t) > abs(t_env) * (1.0 + 1e-9):
                # outside the envelope: loss of the envelope point, scaled ~ torque^2 (fill only)
                scale = (t / t_env) ** 2 if abs(t_env) > 1e-9 else 1.0
                t = t_env
                feasible[a, b] = False
            else:
                feasible[a, b] = True
            ok, i_d, i_q = _operating_point(t, w, r, ld, lq, psi, p, i_max, v_max)
            if not ok:
                feasible[a, b] = False
            out[a, b] = scale * _loss_of(w, i_d, i_q, r, ld, lq, psi, p, kh, ke, cfr, cwi)


@dataclass(frozen=True)
class IpmOperatingPoints:
    """Currents, voltages, torque and losses at given (speed, torque) points (arrays, SI)."""

    feasible: np.ndarray
    id_a: np.ndarray
    iq_a: np.ndarray
    vd_v: np.ndarray
    vq_v: np.ndarray
    loss_w: np.ndarray


def operating_points(params: IpmParameters, speed_radps, torque_nm) -> IpmOperatingPoints:
    """Least-current control point (MTPA / field weakening) at (speed rad/s, torque N m), arrays broadcast."""
    s, t = np.broadcast_arrays(np.asarray(speed_radps, float), np.asarray(torque_nm, float))
    r, ld, lq, psi, p, i_max, v_max = params._args()
    kh, ke, cfr, cwi = params._loss_args()
    n = s.size
    feas = np.zeros(n, bool)
    ids = np.zeros(n)
    iqs = np.zeros(n)
    for k, (w, tq) in enumerate(zip(s.ravel(), t.ravel(), strict=True)):
        ok, i_d, i_q = _operating_point(tq, w, r, ld, lq, psi, p, i_max, v_max)
        feas[k], ids[k], iqs[k] = ok, i_d, i_q
    w_e = p * s.ravel()
    vd = r * ids - w_e * lq * iqs
    vq = r * iqs + w_e * (ld * ids + psi)
    loss = np.array(
        [_loss_of(w, a, b, r, ld, lq, psi, p, kh, ke, cfr, cwi) for w, a, b in zip(s.ravel(), ids, iqs, strict=True)]
    )
    shape = s.shape
    return IpmOperatingPoints(
        feas.reshape(shape),
        ids.reshape(shape),
        iqs.reshape(shape),
        vd.reshape(shape),
        vq.reshape(shape),
        loss.reshape(shape),
    )


def torque_envelope(params: IpmParameters, speed_radps) -> tuple[np.ndarray, np.ndarray]:
    """(motoring max, generating min) torque over speed within current circle and voltage ellipse, N m."""
    s = np.ascontiguousarray(np.asarray(speed_radps, float).ravel())
    args = params._args()
    tmax = np.empty_like(s)
    tmin = np.empty_like(s)
    _envelope(s, *args, 1.0, tmax)
    _envelope(s, *args, -1.0, tmin)
    return tmax, tmin


def mtpa_angle_rad(params: IpmParameters, current_a: float) -> float:
    """MTPA current angle beta from the q axis (i_d = -I sin beta) at current amplitude, rad (closed form)."""
    dl = params.ld_h - params.lq_h
    psi = params.psi_pm_vs
    if abs(dl) < 1e-15:
        return 0.0
    i_d = (math.sqrt(psi * psi + 8.0 * dl * dl * current_a**2) - psi) / (4.0 * dl)
    return math.asin(min(1.0, max(0.0, -i_d / current_a)))


def base_speed_radps(params: IpmParameters) -> float:
    """Corner speed at I_max on MTPA from the voltage limit (R neglected), mechanical rad/s."""
    r, ld, lq, psi, p, i_max, v_max = params._args()
    dl = ld - lq
    if abs(dl) < 1e-15:
        i_d = 0.0
    else:
        i_d = (math.sqrt(psi * psi + 8.0 * dl * dl * i_max * i_max) - psi) / (4.0 * dl)
    iq = math.sqrt(max(i_max**2 - i_d**2, 0.0))
    return v_max / math.hypot(ld * i_d + psi, lq * iq) / p


def ipm_map(
    params: IpmParameters,
    max_speed_radps: float,
    n_speed: int = STANDARD_SPEED_POINTS,
    n_torque: int = STANDARD_TORQUE_POINTS,
    power_limit_w: float | None = None,
) -> MachineMap:
    """Envelope and loss map of one IPM machine on a uniform (speed, torque) grid.

    ``power_limit_w`` caps the envelope at a rated mechanical power (inverter/battery rating), W.
    Raises :class:`InputError` if the DC voltage is too low to reach ``max_speed_radps`` with any torque.
    """
    check_finite("max_speed_radps", max_speed_radps, "> 0")
    reach = params.max_speed_radps
    if max_speed_radps > reach:
        rpm = RPM_PER_RADPS
        raise InputError(
            f"V_dc = {params.dc_voltage_v:.0f} V too low for max speed {max_speed_radps * rpm:.0f} rpm: "
            f"with psi_pm = {params.psi_pm_vs:.4g} V s, L_d = {params.ld_h * 1e3:.4g} mH, "
            f"I_max = {params.current_max_a:.0f} A the machine reaches {reach * rpm:.0f} rpm",
            field="dc_voltage_v",
        )
    s = np.linspace(0.0, max_speed_radps, n_speed)
    tmax, tmin = torque_envelope(params, s)
    if power_limit_w is not None:
        cap = power_limit_w / np.maximum(s, 1e-9)
        tmax = np.minimum(tmax, cap)
        tmin = np.maximum(tmin, -cap)
    if tmax[-1] <= 0.0:
        raise InputError(
            f"no torque at max speed {max_speed_radps:.0f} rad/s with V_dc = {params.dc_voltage_v} V",
            field="dc_voltage_v",
        )
    t_cap = float(max(tmax.max(), -tmin.min()))
    t = np.linspace(-t_cap, t_cap, n_torque)
    loss = np.empty((n_speed, n_torque))
    feasible = np.empty((n_speed, n_torque), np.bool_)
    _loss_grid(s, t, tmax, tmin, *params._args(), *params._loss_args(), loss, feasible)
    return MachineMap(s, t, loss, tmax, tmin, "IPM dq model (evbench.components.machine.ipm)")


# design rules used to derive dq parameters from a rating (assumption, typical traction IPM)
DEFAULT_POLE_PAIRS = 4
DEFAULT_SALIENCY = 2.5  # L_q / L_d
DEFAULT_CHARACTERISTIC_RATIO = 1.0  # (psi/L_d) / I_max: 1 -> constant power to high speed
DEFAULT_COPPER_FRACTION = 0.07  # copper loss at I_max / peak power
DEFAULT_IRON_FRACTION = 0.008  # iron loss at max speed no-load / peak power (hyst:eddy = 1:1 at base)
DEFAULT_MECH_FRACTION = 0.004  # mechanical loss at max speed / peak power


def ipm_from_rating(
    peak_torque_nm: float,
    peak_power_w: float,
    max_speed_radps: float,
    dc_voltage_v: float,
    pole_pairs: int = DEFAULT_POLE_PAIRS,
    saliency: float = DEFAULT_SALIENCY,
    characteristic_ratio: float = DEFAULT_CHARACTERISTIC_RATIO,
) -> IpmParameters:
    """dq parameters of an IPM delivering ``peak_torque_nm`` up to the corner speed P/T at ``dc_voltage_v``.

    Design rule (assumption): L_q = saliency L_d, psi/L_d = characteristic_ratio I_max; psi from the
    voltage limit at the corner speed, I_max from the MTPA torque; R and loss coefficients from the
    fractions DEFAULT_*_FRACTION of peak power.
    """
    for name, v in (
        ("peak_torque_nm", peak_torque_nm),
        ("peak_power_w", peak_power_w),
        ("max_speed_radps", max_speed_radps),
        ("dc_voltage_v", dc_voltage_v),
    ):
        check_finite(name, v, "> 0")
    if saliency < 1.0:
        raise InputError(f"saliency L_q/L_d = {saliency} < 1; accepted >= 1", field="saliency")
    w_base = peak_power_w / peak_torque_nm
    # normalised machine: I_max = 1, psi = 1 -> L_d = 1/kappa, L_q = xi L_d
    ld_n = 1.0 / characteristic_ratio
    lq_n = saliency * ld_n
    t_n = _mtpa_torque_at_current(1.0, ld_n, lq_n, 1.0, float(pole_pairs))  # torque per (psi * I_max)
    dl = ld_n - lq_n
    i_d = 0.0 if abs(dl) < 1e-15 else (math.sqrt(1.0 + 8.0 * dl * dl) - 1.0) / (4.0 * dl)
    iq = math.sqrt(max(1.0 - i_d * i_d, 0.0))
    flux_n = math.hypot(ld_n * i_d + 1.0, lq_n * iq)  # |psi_s| / psi at the MTPA point of I_max
    v_max = DEFAULT_MODULATION * dc_voltage_v / SQRT3
    psi = v_max / (pole_pairs * w_base * flux_n) * 0.97  # 3 % margin for the resistive drop
    i_max = peak_torque_nm / (t_n * psi)
    ld = psi / (characteristic_ratio * i_max)
    r = DEFAULT_COPPER_FRACTION * peak_power_w / (1.5 * i_max**2)
    w_e_max = pole_pairs * max_speed_radps
    w_e_base = pole_pairs * w_base
    # iron: at max speed in field weakening |psi_s| ~ V_max / w_e; split hysteresis/eddy 1:1 at base speed
    psi_fw = v_max / w_e_max
    k_sum = DEFAULT_IRON_FRACTION * peak_power_w / psi_fw**2
    kh = k_sum / (w_e_max + w_e_max**2 / w_e_base)
    ke = kh / w_e_base
    c_fr = 0.5 * DEFAULT_MECH_FRACTION * peak_power_w / max_speed_radps
    c_wi = 0.5 * DEFAULT_MECH_FRACTION * peak_power_w / max_speed_radps**3
    return IpmParameters(
        r, ld, saliency * ld, psi, int(pole_pairs), i_max, float(dc_voltage_v), DEFAULT_MODULATION, kh, ke, c_fr, c_wi
    )


def ipm_drive_map(
    params: IpmParameters,
    max_speed_radps: float,
    inverter,
    n_speed: int = STANDARD_SPEED_POINTS,
    n_torque: int = STANDARD_TORQUE_POINTS,
    power_limit_w: float | None = None,
) -> MachineMap:
    """Machine + inverter map (in-wheel motor study, Fig. 2: overall efficiency of the electric drive) of one IPM.

    The inverter loss (``components.inverter.inverter_loss_w``) is evaluated with the dq point's
    current amplitude, modulation index m = |v| / (V_dc/2) and power factor cos(angle(v) - angle(i)).
    Note: the longitudinal kernel applies a constant inverter efficiency on top of the machine map;
    use this map where the inverter loss is wanted inside the map (then set inverter_efficiency to 1).
    """
    from ..inverter import inverter_loss_w

    base = ipm_map(params, max_speed_radps, n_speed, n_torque, power_limit_w)
    S, T = np.meshgrid(base.speed_radps, base.torque_nm, indexing="ij")
    tmax = base.max_torque_nm[:, None]
    tmin = base.min_torque_nm[:, None]
    tq = np.clip(T, tmin, tmax)  # inverter loss of points outside the envelope: at the envelope (fill only)
    op = operating_points(params, S, tq)
    i_amp = np.hypot(op.id_a, op.iq_a)
    v_amp = np.hypot(op.vd_v, op.vq_v)
    with np.errstate(invalid="ignore", divide="ignore"):
        pf = np.where(i_amp * v_amp > 0, (op.vd_v * op.id_a + op.vq_v * op.iq_a) / (i_amp * v_amp), 1.0)
    m = v_amp / (params.dc_voltage_v / 2.0)
    loss = base.loss_w + inverter_loss_w(inverter, i_amp, params.dc_voltage_v, m, pf)
    return MachineMap(
        base.speed_radps,
        base.torque_nm,
        loss,
        base.max_torque_nm,
        base.min_torque_nm,
        f"IPM dq model + inverter ({inverter.name})",
    )
