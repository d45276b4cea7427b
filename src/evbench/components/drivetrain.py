"""Drivetrain physics shared by every vehicle model: axle force envelopes and the AWD torque split.

- :func:`_axle_capacity`: the largest wheel force of an axle at a motor speed (machine envelope scaled by
  the pack voltage, gear ratio, gearbox efficiency, traction limit);
- :func:`_axle_power`: the DC power an axle draws for a wheel force (gearbox, machine loss map, inverter);
- :func:`_best_split`: the front share of a total wheel force that minimises the DC power (AWD);
- :func:`wheel_torques`: per-wheel torques of the handling model from a total torque demand.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from .machine.maps import bilinear, interp_uniform


class Drivetrain(NamedTuple):
    """Axle torque limits at the wheels and the split of a total torque demand (SI)."""

    drive_front_share: float
    torque_max_front_nm: float  # axle, at the wheels
    power_max_front_w: float
    torque_max_rear_nm: float
    power_max_rear_w: float
    brake_front_share: float
    wheel_radius_m: float


@njit(cache=True, inline="always", error_model="numpy")
def _axle_capacity(tmax_tab, w_dx, w_max, w_m, gear, eta_gb, r, fz, mu, v_ratio):
    """Max wheel force of an axle at motor speed w_m: envelope (voltage-scaled) and traction limit."""
    if w_m > w_max * 1.0001:
        return 0.0
    t_env = interp_uniform(0.0, w_dx, tmax_tab, w_m / v_ratio)
    f = t_env * gear * eta_gb / r
    f_trac = mu * fz
    return f if f < f_trac else f_trac


@njit(cache=True, inline="always", error_model="numpy")
def _axle_power(f_wheel, w_m, gear, eta_gb, r, loss_tab, w_dx, t_y0, t_dy, eta_inv, out):
    """DC power of one axle for wheel force f_wheel (N); fills out = (torque, gb loss, m loss, inv loss)."""
    if f_wheel >= 0.0:
        t_m = f_wheel * r / (gear * eta_gb)
    else:
        t_m = f_wheel * r * eta_gb / gear
    p_wheel = f_wheel * w_m * r / gear
    p_mech = t_m * w_m
    p_loss = bilinear(0.0, w_dx, t_y0, t_dy, loss_tab, w_m, t_m) if (w_m > 0.0 or t_m != 0.0) else 0.0
    p_el = p_mech + p_loss
    if p_el >= 0.0:
        p_dc = p_el / eta_inv
    else:
        p_dc = p_el * eta_inv
    out[0] = t_m
    out[1] = abs(p_mech - p_wheel)
    out[2] = p_loss
    out[3] = abs(p_dc - p_el)
    return p_dc


@njit(cache=True, inline="always", error_model="numpy")
def _split_power(s, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v, buf):
    pf = _axle_power(s * f_total, w_f, gear[v, 0], eta_gb[v, 0], r[v, 0], loss_tabs[mi[v, 0]], w_dx[v, 0],
                     t_y0[v, 0], t_dy[v, 0], eta_inv[v, 0], buf)  # fmt: skip
    pr = _axle_power((1.0 - s) * f_total, w_r, gear[v, 1], eta_gb[v, 1], r[v, 1], loss_tabs[mi[v, 1]],
                     w_dx[v, 1], t_y0[v, 1], t_dy[v, 1], eta_inv[v, 1], buf)  # fmt: skip
    return pf + pr


@njit(cache=True, error_model="numpy")
def _best_split(f_total, s_lo, s_hi, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v,
                n_pts, n_ref, buf):  # fmt: skip
    """Front share of the wheel force minimising DC power within [s_lo, s_hi].

    Coarse scan of ``n_pts`` shares (both ends included), a parabola through the best point and its
    neighbours (exact for losses quadratic in torque), then ``n_ref`` golden-section steps.
    """
    if s_hi - s_lo < 1e-9:
        return s_lo
    best_s = s_lo
    best_p = 1e300
    p_prev = 1e300
    p_left = 1e300
    p_right = 1e300
    step = (s_hi - s_lo) / (n_pts - 1)
    for k in range(n_pts):
        s = s_lo + k * step
        p = _split_power(s, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v, buf)
        if p < best_p:
            best_p = p
            best_s = s
            p_left = p_prev
            p_right = 1e300
        elif p_right == 1e300 and abs(s - best_s - step) < 1e-12:
            p_right = p
        p_prev = p
    if p_left < 1e299 and p_right < 1e299:
        curv = p_left - 2.0 * best_p + p_right
        if curv > 0.0:
            s_v = best_s - 0.5 * step * (p_right - p_left) / curv
            p_v = _split_power(s_v, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v,
                               buf)  # fmt: skip
            if p_v < best_p:
                best_p = p_v
                best_s = s_v
    if n_ref == 0:
        return best_s
    a = max(s_lo, best_s - step)
    b = min(s_hi, best_s + step)
    gr = 0.6180339887498949
    c = b - gr * (b - a)
    d = a + gr * (b - a)
    pc = _split_power(c, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v, buf)
    pd = _split_power(d, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v, buf)
    for _ in range(n_ref):
        if pc < pd:
            b = d
            d = c
            pd = pc
            c = b - gr * (b - a)
            pc = _split_power(c, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v,
                              buf)  # fmt: skip
        else:
            a = c
            c = d
            pc = pd
            d = a + gr * (b - a)
            pd = _split_power(d, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v,
                              buf)  # fmt: skip
    s_ref = 0.5 * (a + b)
    p_ref = _split_power(s_ref, f_total, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx, t_y0, t_dy, eta_inv, v,
                         buf)  # fmt: skip
    return s_ref if p_ref < best_p else best_s


@njit(cache=True)
def _axle_torque(demand, t_max, p_max, omega):
    if demand <= 0.0:
        return demand
    lim = t_max
    if omega > 1.0:
        lim = min(lim, p_max / omega)
    return min(demand, lim)


@njit(cache=True)
def wheel_torques(total_nm, omega_front_radps, omega_rear_radps, tr):
    """Per-wheel torques FL, FR, RL, RR from a total demand: drive split by axle (equal left/right, open
    differential or two in-wheel machines), limited by each axle's torque/power envelope; braking split by
    ``brake_front_share`` (friction brakes, unlimited)."""
    out = np.zeros(4)
    if total_nm >= 0.0:
        wf = omega_front_radps
        wr = omega_rear_radps
        tf = _axle_torque(total_nm * tr.drive_front_share, tr.torque_max_front_nm, tr.power_max_front_w, wf)
        trr = _axle_torque(total_nm * (1.0 - tr.drive_front_share), tr.torque_max_rear_nm, tr.power_max_rear_w, wr)
    else:
        tf = total_nm * tr.brake_front_share
        trr = total_nm * (1.0 - tr.brake_front_share)
    out[0] = out[1] = 0.5 * tf
    out[2] = out[3] = 0.5 * trr
    return out
