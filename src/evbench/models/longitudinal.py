"""Longitudinal vehicle model: cycle following, consumption, acceleration and top speed (numba).

Seed 004 §4.1 (longitudinal simulation of the reference model) and seed 003 §2.1 (resistance forces):

    F_res = 1/2 rho c_d A v^2 + m g (f_r cos(theta) + sin(theta))          (aero, rolling, grade)
    F_x   = m_eff a + F_res,  m_eff = m + (4 J_wheel + sum J_rotor i^2) / r^2   (inertia incl. rotating masses)

The cycle kernel is forward-facing with a perfect driver: each step it asks for the cycle's next speed;
if the drive units (torque envelope, traction limit mu F_z with load transfer, max motor speed, battery)
cannot deliver it, the vehicle falls behind and catches up later, and the shortfall is reported.
Per step and axle: wheel force -> motor torque/speed (gear ratio, gearbox efficiency) -> machine loss
map -> inverter -> battery (simple constant efficiency, seed 004 Table 1, or the pack ECM). For AWD the
front/rear split of the wheel force is chosen every step to minimise battery power (seed 004 §4.1.2:
"the configuration with the least required electrical power for each time step"); we scan the feasible
split range coarsely (both single-axle extremes included), take the vertex of a parabola through the best
point and its neighbours (exact where losses are quadratic in torque) and optionally refine by golden-section
search, instead of the seed's exhaustive 1 % steps (same energy to 0.001 % on the built-in AWD cars).
Regenerative braking is blended: regen takes the braking force up to the machine's generating envelope,
a deceleration limit and the battery charge power limit, fading out at low speed; friction brakes take
the rest, so regen energy never exceeds the wheel braking energy.

Arrays carry a leading variant axis; accumulator and channel indices are the named constants below.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numba import njit, prange

from ..components.battery import pack_power_step
from ..components.drivetrain import _axle_capacity, _axle_power, _best_split
from ..components.machine.maps import interp_uniform
from ..core.units import G_MPS2

FRONT, REAR = 0, 1

# energy accumulators (J), index names
E_WHEEL_TRACTION = 0  # positive tractive work at the wheels
E_WHEEL_BRAKING = 1  # braking work demanded at the wheels (>= 0)
E_REGEN_WHEEL = 2  # part of the braking work taken by regeneration (>= 0)
E_FRICTION_BRAKE = 3  # part taken by the friction brakes (>= 0)
E_AERO = 4
E_ROLLING = 5
E_GRADE = 6  # signed
E_GEARBOX_LOSS = 7
E_MACHINE_LOSS = 8
E_INVERTER_LOSS = 9
E_BATTERY_LOSS = 10
E_AUX = 11
E_BATTERY_NET = 12  # internal (chemical) battery energy drawn, net of regen, J
E_BATTERY_OUT = 13  # internal energy drawn while discharging
E_BATTERY_IN = 14  # internal energy stored while charging (>= 0)
E_DC_OUT = 15  # energy at the DC bus while discharging
DISTANCE_M = 16
MAX_SHORTFALL_MPS = 17
TIME_BEHIND_S = 18
POWER_LIMITED_S = 19
FINAL_SOC = 20
N_SUMS = 21
SUM_NAMES = (
    "wheel_traction", "wheel_braking", "regen_wheel", "friction_brake", "aero", "rolling", "grade",
    "gearbox_loss", "machine_loss", "inverter_loss", "battery_loss", "auxiliaries", "battery_net",
    "battery_out", "battery_in", "dc_out", "distance_m", "max_shortfall_mps", "time_behind_s",
    "power_limited_s", "final_soc",
)  # fmt: skip

# recorded channels
CH_SPEED, CH_TARGET, CH_ACCEL, CH_FORCE, CH_P_BATT, CH_SOC = 0, 1, 2, 3, 4, 5
CH_TQ_F, CH_TQ_R, CH_W_F, CH_W_R, CH_P_FRICTION, CH_SPLIT, CH_V_PACK = 6, 7, 8, 9, 10, 11, 12
N_CH = 13
CHANNEL_NAMES = (
    "speed_mps", "target_speed_mps", "accel_mps2", "wheel_force_n", "battery_power_w", "soc",
    "motor_torque_front_nm", "motor_torque_rear_nm", "motor_speed_front_radps", "motor_speed_rear_radps",
    "friction_brake_power_w", "front_force_share", "pack_voltage_v",
)  # fmt: skip


class BatteryMode(StrEnum):
    """Battery model in the cycle: constant efficiency or pack equivalent circuit."""

    SIMPLE = "simple"
    ECM = "ecm"


@dataclass(frozen=True)
class LongitudinalSettings:
    """Solver and environment settings, kept apart from the vehicle.

    air_density_kgpm3: 1.2 (WLTP-like 20-25 degC); road_friction: tyre-road mu for the traction limit;
    split_points / split_refine: AWD split search (coarse scan points incl. both ends, then a parabolic
    step; optional golden-section iterations);
    trace_tolerance_mps: shortfall above which the trace counts as missed (WLTP: 2 km/h);
    initial_soc: start SOC of the ECM battery; accel_dt_s: step of the acceleration run.
    """

    air_density_kgpm3: float = 1.2
    road_friction: float = 1.0
    battery_mode: BatteryMode = BatteryMode.SIMPLE
    split_points: int = 3
    split_refine: int = 0
    trace_tolerance_mps: float = 2.0 / 3.6
    initial_soc: float = 0.9
    accel_dt_s: float = 0.01
    record: bool = True

    def __post_init__(self) -> None:
        from ..core.errors import InputError

        if not 0.5 <= self.air_density_kgpm3 <= 1.6:
            raise InputError("air_density_kgpm3 outside 0.5-1.6", field="air_density_kgpm3")
        if not 0.1 <= self.road_friction <= 1.5:
            raise InputError("road_friction outside 0.1-1.5", field="road_friction")
        if self.split_points < 2 or self.split_refine < 0:
            raise InputError("split_points >= 2 and split_refine >= 0 required", field="split_points")
        if not 0.05 <= self.initial_soc <= 1.0:
            raise InputError("initial_soc outside 0.05-1", field="initial_soc")
        object.__setattr__(self, "battery_mode", BatteryMode(self.battery_mode))


@njit(cache=True, error_model="numpy")
def _cycle_one(
    v,
    t, v_cyc, grade, mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, eta_inv,
    w_max, w_dx, t_y0, t_dy, mi, loss_tabs, tmax_tabs, p_aux, eta_batt, regen_decel, regen_p_max, regen_fade,
    battery_mode, e_gross, soc0, ecm_soc, ecm_ocv, ecm_r0, ecm_scal, v_nom, rho, mu, n_pts, n_ref, tol,
    sums, hist, record,
):  # fmt: skip
    """Simulate variant ``v`` over the cycle (fills ``sums[v]`` and, if record, ``hist[v]``)."""
    nt = t.shape[0]
    buf = np.zeros(4)
    spd = v_cyc[0]
    soc = soc0
    v1 = 0.0
    v2 = 0.0
    v_pack = v_nom[v]
    acc = np.zeros(N_SUMS)
    acc[FINAL_SOC] = soc0
    if record:
        hist[v, 0, CH_SPEED] = spd
        hist[v, 0, CH_TARGET] = v_cyc[0]
        hist[v, 0, CH_SOC] = soc
        hist[v, 0, CH_V_PACK] = v_pack
    for k in range(nt - 1):
        dt = t[k + 1] - t[k]
        target = v_cyc[k + 1]
        sin_g = grade[k + 1] / math.sqrt(1.0 + grade[k + 1] ** 2)
        cos_g = 1.0 / math.sqrt(1.0 + grade[k + 1] ** 2)
        v_ratio = v_pack / v_nom[v] if battery_mode == 1 else 1.0
        if v_ratio > 1.0:
            v_ratio = 1.0
        # demanded step
        a = (target - spd) / dt
        new_spd = target
        f_x = 0.0
        f_aero = 0.0
        f_roll = 0.0
        f_grade = 0.0
        limited = False
        for _it in range(2):
            vm = 0.5 * (spd + new_spd)
            f_aero = 0.5 * rho * cda[v] * vm * vm
            moving = vm > 1e-6
            f_roll = mass[v] * G_MPS2 * crr[v] * cos_g if moving else 0.0
            f_grade = mass[v] * G_MPS2 * sin_g
            f_res = f_aero + f_roll + f_grade
            if not moving and f_grade < 0.0 and a <= 0.0:
                f_res = 0.0  # standing on the brakes
                f_grade = 0.0
            f_x = m_eff[v] * a + f_res
            # capability
            fzf = mass[v] * (G_MPS2 * front_frac[v] * cos_g - a * cg_h[v] / wheelbase[v])
            fzr = mass[v] * G_MPS2 * cos_g - fzf
            cap = 0.0
            for ax in range(2):
                if has_axle[v, ax]:
                    w_m = vm / r[v, ax] * gear[v, ax]
                    fz = fzf if ax == FRONT else fzr
                    cap += _axle_capacity(tmax_tabs[mi[v, ax]], w_dx[v, ax], w_max[v, ax], w_m, gear[v, ax],
                                          eta_gb[v, ax], r[v, ax], fz, mu, v_ratio)  # fmt: skip
            if f_x > cap and f_x > 0.0:
                limited = True
                f_x = cap
                a = (f_x - f_res) / m_eff[v]
                new_spd = spd + a * dt
                if new_spd < 0.0:
                    new_spd = 0.0
                    a = -spd / dt
            else:
                break
        vm = 0.5 * (spd + new_spd)
        ds = vm * dt
        w_f = vm / r[v, 0] * gear[v, 0] if has_axle[v, 0] else 0.0
        w_r = vm / r[v, 1] * gear[v, 1] if has_axle[v, 1] else 0.0
        # split the wheel force between axles
        f_drive = 0.0
        f_fric = 0.0
        share = 0.0
        if f_x >= 0.0:
            f_drive = f_x
        else:
            f_brake = -f_x
            fade = 1.0 if regen_fade[v] <= 0.0 else min(1.0, vm / regen_fade[v])
            f_regen_lim = regen_decel[v] * mass[v] * fade
            cap_gen = 0.0
            for ax in range(2):
                if has_axle[v, ax]:
                    w_m = w_f if ax == 0 else w_r
                    if w_m <= w_max[v, ax] * 1.0001:
                        t_env = interp_uniform(0.0, w_dx[v, ax], tmax_tabs[mi[v, ax]], w_m / v_ratio)
                        cap_gen += t_env * gear[v, ax] / (eta_gb[v, ax] * r[v, ax])
            f_regen = min(f_brake, f_regen_lim, cap_gen)
            f_drive = -f_regen
            f_fric = f_brake - f_regen
        p_dc = 0.0
        gb_loss = 0.0
        m_loss = 0.0
        inv_loss = 0.0
        tq_f = 0.0
        tq_r = 0.0
        if f_drive != 0.0 or vm > 1e-6:  # spinning machines have no-load losses even at zero torque
            both = has_axle[v, 0] and has_axle[v, 1]
            if both and f_drive == 0.0:
                share = 0.5  # coasting: both machines spin unloaded
            elif both:
                capf = _axle_capacity(tmax_tabs[mi[v, 0]], w_dx[v, 0], w_max[v, 0], w_f, gear[v, 0],
                                      eta_gb[v, 0], r[v, 0], 1e12, mu, v_ratio)  # fmt: skip
                capr = _axle_capacity(tmax_tabs[mi[v, 1]], w_dx[v, 1], w_max[v, 1], w_r, gear[v, 1],
                                      eta_gb[v, 1], r[v, 1], 1e12, mu, v_ratio)  # fmt: skip
                fa = abs(f_drive)
                s_lo = max(0.0, 1.0 - capr / fa) if fa > 0 else 0.0
                s_hi = min(1.0, capf / fa) if fa > 0 else 1.0
                if s_lo > s_hi:
                    s_lo = s_hi = capf / (capf + capr) if capf + capr > 0 else 0.5
                share = _best_split(f_drive, s_lo, s_hi, w_f, w_r, gear, eta_gb, r, loss_tabs, mi, w_dx,
                                    t_y0, t_dy, eta_inv, v, n_pts, n_ref, buf)  # fmt: skip
            else:
                share = 1.0 if has_axle[v, 0] else 0.0
            for ax in range(2):
                if not has_axle[v, ax]:
                    continue
                f_ax = f_drive * (share if ax == 0 else 1.0 - share)
                w_m = w_f if ax == 0 else w_r
                p_dc += _axle_power(f_ax, w_m, gear[v, ax], eta_gb[v, ax], r[v, ax], loss_tabs[mi[v, ax]],
                                    w_dx[v, ax], t_y0[v, ax], t_dy[v, ax], eta_inv[v, ax], buf)  # fmt: skip
                gb_loss += buf[1]
                m_loss += buf[2]
                inv_loss += buf[3]
                if ax == 0:
                    tq_f = buf[0]
                else:
                    tq_r = buf[0]
            # regen charge power limit: scale regen back (to friction) if the battery cannot take it
            if f_drive < 0.0 and -p_dc > regen_p_max[v]:
                scale = regen_p_max[v] / -p_dc
                f_fric += -f_drive * (1.0 - scale)
                f_drive *= scale
                p_dc *= scale
                gb_loss *= scale
                m_loss *= scale
                inv_loss *= scale
                tq_f *= scale
                tq_r *= scale
        p_dc += p_aux[v]
        # battery
        if battery_mode == 1:
            cur, v_pack, soc_n, v1, v2, loss_b, p_del = pack_power_step(
                p_dc, soc, v1, v2, dt, ecm_soc[v], ecm_ocv[v], ecm_r0[v], ecm_scal[v, 0], ecm_scal[v, 1],
                ecm_scal[v, 2], ecm_scal[v, 3], ecm_scal[v, 4], ecm_scal[v, 5], ecm_scal[v, 6],
            )  # fmt: skip
            p_int = p_del + loss_b
            soc = soc_n
        else:
            p_int = p_dc / eta_batt[v] if p_dc >= 0.0 else p_dc * eta_batt[v]
            loss_b = abs(p_int - p_dc)
            soc -= p_int * dt / e_gross[v]
        # accumulate
        if f_x >= 0.0:
            acc[E_WHEEL_TRACTION] += f_x * ds
        else:
            acc[E_WHEEL_BRAKING] += -f_x * ds
            acc[E_REGEN_WHEEL] += -f_drive * ds
            acc[E_FRICTION_BRAKE] += f_fric * ds
        acc[E_AERO] += f_aero * ds
        acc[E_ROLLING] += f_roll * ds
        acc[E_GRADE] += f_grade * ds
        acc[E_GEARBOX_LOSS] += gb_loss * dt
        acc[E_MACHINE_LOSS] += m_loss * dt
        acc[E_INVERTER_LOSS] += inv_loss * dt
        acc[E_BATTERY_LOSS] += loss_b * dt
        acc[E_AUX] += p_aux[v] * dt
        acc[E_BATTERY_NET] += p_int * dt
        if p_int >= 0.0:
            acc[E_BATTERY_OUT] += p_int * dt
            acc[E_DC_OUT] += p_dc * dt
        else:
            acc[E_BATTERY_IN] += -p_int * dt
        acc[DISTANCE_M] += ds
        short = target - new_spd
        if short > acc[MAX_SHORTFALL_MPS]:
            acc[MAX_SHORTFALL_MPS] = short
        if short > tol:
            acc[TIME_BEHIND_S] += dt
        if limited:
            acc[POWER_LIMITED_S] += dt
        spd = new_spd
        if record:
            hist[v, k + 1, CH_SPEED] = spd
            hist[v, k + 1, CH_TARGET] = target
            hist[v, k + 1, CH_ACCEL] = a
            hist[v, k + 1, CH_FORCE] = f_x
            hist[v, k + 1, CH_P_BATT] = p_int
            hist[v, k + 1, CH_SOC] = soc
            hist[v, k + 1, CH_TQ_F] = tq_f
            hist[v, k + 1, CH_TQ_R] = tq_r
            hist[v, k + 1, CH_W_F] = w_f
            hist[v, k + 1, CH_W_R] = w_r
            hist[v, k + 1, CH_P_FRICTION] = f_fric * vm
            hist[v, k + 1, CH_SPLIT] = share
            hist[v, k + 1, CH_V_PACK] = v_pack
    acc[FINAL_SOC] = soc
    for j in range(N_SUMS):
        sums[v, j] = acc[j]


@njit(cache=True, parallel=True)
def cycle_kernel(
    t, v_cyc, grade, mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, eta_inv,
    w_max, w_dx, t_y0, t_dy, mi, loss_tabs, tmax_tabs, p_aux, eta_batt, regen_decel, regen_p_max, regen_fade,
    battery_mode, e_gross, soc0, ecm_soc, ecm_ocv, ecm_r0, ecm_scal, v_nom, rho, mu, n_pts, n_ref, tol,
    sums, hist, record,
):  # fmt: skip
    """Simulate every variant over the cycle in parallel; fills ``sums`` (n, N_SUMS) and, if record, ``hist``."""
    for v in prange(mass.shape[0]):
        _cycle_one(
            v, t, v_cyc, grade, mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, eta_inv,  w_max, w_dx, t_y0, t_dy, mi, loss_tabs, tmax_tabs, p_aux, eta_batt, regen_decel, regen_p_max, regen_fade,  battery_mode, e_gross, soc0, ecm_soc, ecm_ocv, ecm_r0, ecm_scal, v_nom, rho, mu, n_pts, n_ref, tol,  sums, hist, record,
        )  # fmt: skip


@njit(cache=True, error_model="numpy")
def _accel_one(
    v,
    mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, w_max, w_dx, mi, tmax_tabs,
    v_max_limit, rho, mu, dt, t_end, v_target, v_ratio, out_time, hist_v, record,
):  # fmt: skip
    """Full-power run of variant ``v`` from standstill; out_time[v] = time to v_target (inf if not reached)."""
    nsteps = int(t_end / dt)
    spd = 0.0
    a = 0.0
    out_time[v] = np.inf
    for k in range(nsteps):
        f_res = 0.5 * rho * cda[v] * spd * spd + mass[v] * G_MPS2 * crr[v]
        fzf = mass[v] * (G_MPS2 * front_frac[v] - a * cg_h[v] / wheelbase[v])
        fzr = mass[v] * G_MPS2 - fzf
        f = 0.0
        for ax in range(2):
            if has_axle[v, ax]:
                w_m = spd / r[v, ax] * gear[v, ax]
                fz = fzf if ax == FRONT else fzr
                f += _axle_capacity(tmax_tabs[mi[v, ax]], w_dx[v, ax], w_max[v, ax], w_m, gear[v, ax],
                                    eta_gb[v, ax], r[v, ax], fz, mu, v_ratio[v])  # fmt: skip
        a_new = (f - f_res) / m_eff[v]
        a = 0.5 * (a + a_new)  # damp the load-transfer fixed point
        if spd >= v_max_limit[v]:
            a = 0.0
        new_spd = spd + a * dt
        if record:
            hist_v[v, k] = spd
        if new_spd >= v_target and spd < v_target:
            out_time[v] = k * dt + (v_target - spd) / (new_spd - spd) * dt
            if not record:
                break
        spd = new_spd


@njit(cache=True, parallel=True)
def accel_kernel(
    mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, w_max, w_dx, mi, tmax_tabs,
    v_max_limit, rho, mu, dt, t_end, v_target, v_ratio, out_time, hist_v, record,
):  # fmt: skip
    """Full-power acceleration of every variant (parallel over variants)."""
    for v in prange(mass.shape[0]):
        _accel_one(
            v, mass, m_eff, cda, crr, front_frac, cg_h, wheelbase, has_axle, gear, eta_gb, r, w_max, w_dx, mi, tmax_tabs,  v_max_limit, rho, mu, dt, t_end, v_target, v_ratio, out_time, hist_v, record,
        )  # fmt: skip
