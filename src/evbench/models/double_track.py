"""Double-track (four-wheel) vehicle model: planar motion, heave/roll/pitch of the sprung mass, wheel spin,
first-order tyre relaxation, steering ratio, toe/camber change with wheel travel, per-wheel torques.

Pure function ``derivatives(x, u, p, tyres) -> dx`` of named state (:class:`S`), input (:class:`U`) and
parameters (:class:`DoubleTrackParams`); ``rk4_step`` advances it with a fixed step (numba).

Physics (ISO 8855 axes: x forward, y left, z up; roll positive right side down, pitch positive nose down):
- planar: m (v_x' - r v_y) = sum F_x - F_drag, m (v_y' + r v_x) = sum F_y, I_z r' = sum (x_i F_yi - y_i F_xi)
  + sum M_zi (forces at wheel i rotated by its steer angle);
- vertical: wheel load = static + spring (wheel rate in series with the tyre) + damper (bump/rebound) +
  anti-roll bar + geometric lateral transfer through the roll centres (seed 003 equivalent roll stiffness
  model, sprung mass share per axle) + unsprung-mass transfer; sprung mass heave/roll/pitch about the roll
  axis (roll-centre heights) and the ground (no anti-dive/anti-squat geometry: assumption);
- the accelerations that drive the geometric load transfer are first-order lagged states (tau = 5 ms) so
  that the loads are explicit in the state (no algebraic loop) — an assumption with negligible effect;
- kinematics: toe and camber change linearly with wheel travel (seed 000 eq. 28, linear coefficients),
  camber to ground = kinematic camber + body roll; zero static toe/camber (assumption);
- tyres: relaxed slip states d(tan a')/dt = (v_sy - |v_x| tan a')/sigma_a and d k'/dt = (v_sx - |v_x| k')/
  sigma_k (Pacejka §7, non-singular at low speed), relaxation lengths constant at the static load;
  right-side wheels use the left-side file mirrored;
- wheel spin: I_w w' = T_i - F_xi R_e - f_R F_zi R_e sgn(w) (rolling resistance as a torque);
- aerodynamic drag F = 1/2 rho c_d A v_x |v_x| at the CG (lift neglected).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from ..components.tire.kernel import borrowed_view, tire_forces
from ..components.tire.magic_formula import fast_atan, fast_sincos
from ..core.units import G_MPS2

WHEELS = ("fl", "fr", "rl", "rr")
LOAD_TRANSFER_TAU_S = 0.005


# Named indices as module constants (numba reads module globals as compile-time constants).
S_X, S_Y, S_PSI, S_VX, S_VY, S_R = 0, 1, 2, 3, 4, 5
S_Z, S_ZD, S_ROLL, S_ROLLD, S_PITCH, S_PITCHD = 6, 7, 8, 9, 10, 11
S_OMEGA = 12  # 12..15 wheel spin speeds FL, FR, RL, RR, rad/s
S_TAN_ALPHA = 16  # 16..19 relaxed tan(slip angle)
S_KAPPA = 20  # 20..23 relaxed slip ratio
S_AX_LT, S_AY_LT = 24, 25  # lagged accelerations for the geometric load transfer
S_N = 26
U_DELTA = 0  # road-wheel steer angle, rad
U_TORQUE = 1  # 1..4 wheel torques FL, FR, RL, RR, N m (+ drive, - brake)
U_N = 5
A_FZ, A_FX, A_FY, A_MZ, A_ALPHA, A_KAPPA, A_GAMMA, A_TRAVEL = 0, 4, 8, 12, 16, 20, 24, 28  # 4 each
A_AX, A_AY, A_BETA = 32, 33, 34
A_N = 35


class S:
    """Named indices of the state vector (per-wheel blocks FL, FR, RL, RR), same values as ``S_*``."""

    X, Y, PSI, VX, VY, R = S_X, S_Y, S_PSI, S_VX, S_VY, S_R
    Z, ZD, ROLL, ROLLD, PITCH, PITCHD = S_Z, S_ZD, S_ROLL, S_ROLLD, S_PITCH, S_PITCHD
    OMEGA, TAN_ALPHA, KAPPA, AX_LT, AY_LT, N = S_OMEGA, S_TAN_ALPHA, S_KAPPA, S_AX_LT, S_AY_LT, S_N


class U:
    """Named indices of the input vector (``U_*``)."""

    DELTA, TORQUE, N = U_DELTA, U_TORQUE, U_N


class A:
    """Named indices of the auxiliary outputs of :func:`derivatives` (``A_*``)."""

    FZ, FX, FY, MZ, ALPHA, KAPPA, GAMMA, TRAVEL = A_FZ, A_FX, A_FY, A_MZ, A_ALPHA, A_KAPPA, A_GAMMA, A_TRAVEL
    AX, AY, BETA, N = A_AX, A_AY, A_BETA, A_N


class DoubleTrackParams(NamedTuple):
    """Parameters of the double-track model, SI. Per-axle values end in ``_f`` / ``_r``."""

    mass_kg: float
    sprung_mass_kg: float
    yaw_inertia_kgm2: float
    roll_inertia_kgm2: float
    pitch_inertia_kgm2: float
    a_m: float  # CG to front axle
    b_m: float  # CG to rear axle
    cg_height_m: float
    sprung_cg_height_m: float
    track_f_m: float
    track_r_m: float
    roll_center_f_m: float
    roll_center_r_m: float
    ride_rate_f_n_per_m: float  # wheel rate in series with the tyre, per wheel
    ride_rate_r_n_per_m: float
    damper_bump_f_ns_per_m: float
    damper_bump_r_ns_per_m: float
    damper_rebound_f_ns_per_m: float
    damper_rebound_r_ns_per_m: float
    arb_f_nm_per_rad: float
    arb_r_nm_per_rad: float
    unsprung_f_kg: float  # per wheel
    unsprung_r_kg: float
    wheel_radius_f_m: float  # effective rolling radius
    wheel_radius_r_m: float
    wheel_inertia_f_kgm2: float  # per wheel incl. reflected rotor inertia
    wheel_inertia_r_kgm2: float
    camber_gain_f_rad_per_m: float
    camber_gain_r_rad_per_m: float
    toe_gain_f_rad_per_m: float
    toe_gain_r_rad_per_m: float
    sigma_alpha_f_m: float
    sigma_alpha_r_m: float
    sigma_kappa_f_m: float
    sigma_kappa_r_m: float
    cda_m2: float
    air_density_kgpm3: float
    rolling_resistance: float
    tire_kind_f: int
    tire_kind_r: int
    with_mz: bool


@njit(cache=True)
def _wheel_geometry(p, i):
    """(x_i, y_i, front?) of wheel i relative to the CG."""
    if i == 0:
        return p.a_m, 0.5 * p.track_f_m, True
    if i == 1:
        return p.a_m, -0.5 * p.track_f_m, True
    if i == 2:
        return -p.b_m, 0.5 * p.track_r_m, False
    return -p.b_m, -0.5 * p.track_r_m, False


@njit(cache=True)
def static_wheel_loads(p):
    """Static wheel loads FL, FR, RL, RR, N."""
    L = p.a_m + p.b_m
    f = 0.5 * p.mass_kg * G_MPS2 * p.b_m / L
    r = 0.5 * p.mass_kg * G_MPS2 * p.a_m / L
    return np.array([f, f, r, r])


@njit(cache=True, error_model="numpy", fastmath=True)
def derivatives_into(x, u, p, cf, sf, cr, sr, aux, dx):
    """State derivative dx/dt of the double-track model written into ``dx``; fills ``aux`` (:class:`A`)."""
    cfb = borrowed_view(cf)  # no reference counting in the wheel loop (see borrowed_view)
    crb = borrowed_view(cr)
    vx = x[S_VX]
    vy = x[S_VY]
    r = x[S_R]
    psi = x[S_PSI]
    phi = x[S_ROLL]
    phid = x[S_ROLLD]
    th = x[S_PITCH]
    thd = x[S_PITCHD]
    ax_lt = x[S_AX_LT]
    ay_lt = x[S_AY_LT]
    L = p.a_m + p.b_m
    ms_f = p.sprung_mass_kg * p.b_m / L
    ms_r = p.sprung_mass_kg * p.a_m / L
    sin_phi, cos_phi = fast_sincos(phi)
    sin_th, cos_th = fast_sincos(th)
    sd_f, cd_f = fast_sincos(u[U_DELTA])
    fz_front_static = 0.5 * p.mass_kg * G_MPS2 * p.b_m / L
    fz_rear_static = 0.5 * p.mass_kg * G_MPS2 * p.a_m / L
    sum_fx = 0.0
    sum_fy = 0.0
    sum_mz = 0.0
    heave_f = 0.0
    roll_m = 0.0
    pitch_m = 0.0
    for i in range(4):
        xi, yi, front = _wheel_geometry(p, i)
        side = 1.0 if yi > 0.0 else -1.0
        if front:
            k_ride, arb, t_axle = p.ride_rate_f_n_per_m, p.arb_f_nm_per_rad, p.track_f_m
            c_b, c_rb, m_us = p.damper_bump_f_ns_per_m, p.damper_rebound_f_ns_per_m, p.unsprung_f_kg
            rw, iw, cam, toe = (
                p.wheel_radius_f_m,
                p.wheel_inertia_f_kgm2,
                p.camber_gain_f_rad_per_m,
                p.toe_gain_f_rad_per_m,
            )
            s_a, s_k, h_rc, ms_ax, kind = p.sigma_alpha_f_m, p.sigma_kappa_f_m, p.roll_center_f_m, ms_f, p.tire_kind_f
        else:
            k_ride, arb, t_axle = p.ride_rate_r_n_per_m, p.arb_r_nm_per_rad, p.track_r_m
            c_b, c_rb, m_us = p.damper_bump_r_ns_per_m, p.damper_rebound_r_ns_per_m, p.unsprung_r_kg
            rw, iw, cam, toe = (
                p.wheel_radius_r_m,
                p.wheel_inertia_r_kgm2,
                p.camber_gain_r_rad_per_m,
                p.toe_gain_r_rad_per_m,
            )
            s_a, s_k, h_rc, ms_ax, kind = p.sigma_alpha_r_m, p.sigma_kappa_r_m, p.roll_center_r_m, ms_r, p.tire_kind_r
        # suspension travel (bump +) and rate from body heave/roll/pitch
        travel = -(x[S_Z] + yi * sin_phi - xi * sin_th)
        travel_rate = -(x[S_ZD] + yi * phid * cos_phi - xi * thd * cos_th)
        f_spring = k_ride * travel
        f_damp = (c_b if travel_rate > 0.0 else c_rb) * travel_rate
        f_arb = -side * arb * phi / t_axle
        f_susp = f_spring + f_damp + f_arb
        # geometric (roll centre) and unsprung lateral transfer; unsprung longitudinal transfer
        d_geo = -side * (ms_ax * ay_lt * h_rc + 2.0 * m_us * ay_lt * rw) / t_axle
        d_long = (-1.0 if front else 1.0) * 4.0 * m_us * ax_lt * rw / (2.0 * L)
        fz = (fz_front_static if front else fz_rear_static) + f_susp + d_geo + d_long
        if fz < 0.0:
            fz = 0.0
        # steer with toe change (toe-in + steers a left wheel to the right), camber to ground (ISO)
        delta_i = (u[U_DELTA] if front else 0.0) - side * toe * travel
        gamma_i = -side * cam * travel + phi
        # wheel-centre velocity in body axes, then in wheel axes
        vxi = vx - r * yi
        vyi = vy + r * xi
        if toe == 0.0:
            cd, sd = (cd_f, sd_f) if front else (1.0, 0.0)
        else:
            sd, cd = fast_sincos(delta_i)
        vxw = vxi * cd + vyi * sd
        vyw = -vxi * sd + vyi * cd
        omega = x[S_OMEGA + i]
        tan_a = x[S_TAN_ALPHA + i]
        kap = x[S_KAPPA + i]
        alpha = fast_atan(tan_a)
        mirror = side < 0.0
        if front:
            fxw, fyw, mzw = tire_forces(kind, cfb, sf, fz, kap, alpha, gamma_i, vxw, mirror, p.with_mz)
        else:
            fxw, fyw, mzw = tire_forces(kind, crb, sr, fz, kap, alpha, gamma_i, vxw, mirror, p.with_mz)
        fxb = fxw * cd - fyw * sd
        fyb = fxw * sd + fyw * cd
        sum_fx += fxb
        sum_fy += fyb
        sum_mz += xi * fyb - yi * fxb + mzw
        # wheel spin and relaxed slips
        t_rr = p.rolling_resistance * fz * rw * (1.0 if omega >= 0.0 else -1.0)
        dx[S_OMEGA + i] = (u[U_TORQUE + i] - fxw * rw - t_rr) / iw
        dx[S_TAN_ALPHA + i] = (vyw - abs(vxw) * tan_a) / s_a
        dx[S_KAPPA + i] = ((omega * rw - vxw) - abs(vxw) * kap) / s_k
        # sprung-mass loads (spring, damper, bar act on the body)
        heave_f += f_spring + f_damp
        roll_m += yi * cos_phi * (f_spring + f_damp) + yi * f_arb  # arms consistent with the travel kinematics
        pitch_m += -xi * cos_th * (f_spring + f_damp)
        aux[A_FZ + i] = fz
        aux[A_FX + i] = fxw
        aux[A_FY + i] = fyw
        aux[A_MZ + i] = mzw
        aux[A_ALPHA + i] = alpha
        aux[A_KAPPA + i] = kap
        aux[A_GAMMA + i] = gamma_i
        aux[A_TRAVEL + i] = travel
    f_drag = 0.5 * p.air_density_kgpm3 * p.cda_m2 * vx * abs(vx)
    ax = (sum_fx - f_drag) / p.mass_kg
    ay = sum_fy / p.mass_kg
    h_ra = p.roll_center_f_m + (p.roll_center_r_m - p.roll_center_f_m) * p.a_m / L
    arm = p.sprung_cg_height_m - h_ra
    sin_psi, cos_psi = fast_sincos(psi)
    dx[S_X] = vx * cos_psi - vy * sin_psi
    dx[S_Y] = vx * sin_psi + vy * cos_psi
    dx[S_PSI] = r
    dx[S_VX] = ax + r * vy
    dx[S_VY] = ay - r * vx
    dx[S_R] = sum_mz / p.yaw_inertia_kgm2
    dx[S_Z] = x[S_ZD]
    dx[S_ZD] = heave_f / p.sprung_mass_kg
    dx[S_ROLL] = phid
    dx[S_ROLLD] = (p.sprung_mass_kg * arm * (ay * cos_phi + G_MPS2 * sin_phi) + roll_m) / p.roll_inertia_kgm2
    hs = p.sprung_cg_height_m
    dx[S_PITCH] = thd
    dx[S_PITCHD] = (p.sprung_mass_kg * hs * (-ax * cos_th + G_MPS2 * sin_th) + pitch_m) / p.pitch_inertia_kgm2
    dx[S_AX_LT] = (ax - ax_lt) / LOAD_TRANSFER_TAU_S
    dx[S_AY_LT] = (ay - ay_lt) / LOAD_TRANSFER_TAU_S
    aux[A_AX] = ax
    aux[A_AY] = ay
    aux[A_BETA] = math.atan2(vy, max(abs(vx), 0.1))


@njit(cache=True)
def derivatives(x, u, p, cf, sf, cr, sr, aux):
    """State derivative dx/dt (new array) of the double-track model; fills ``aux`` with outputs."""
    dx = np.zeros(S_N)
    derivatives_into(x, u, p, cf, sf, cr, sr, aux, dx)
    return dx


@njit(cache=True)
def rk4_workspace():
    """Scratch arrays of :func:`rk4_step` (k1..k4, x_tmp, aux scratch) — allocate once per run."""
    return np.zeros((5, S_N)), np.zeros(A_N)


@njit(cache=True, error_model="numpy", fastmath=True)
def rk4_step_into(x, u, dt_s, p, cf, sf, cr, sr, aux, k1, k2, k3, k4, xt, aux_scratch):
    """:func:`rk4_step` on separate 1-D work arrays (no array views created per step: each view costs
    atomic reference-count updates in the hot loop)."""
    derivatives_into(x, u, p, cf, sf, cr, sr, aux, k1)
    for j in range(S_N):
        xt[j] = x[j] + 0.5 * dt_s * k1[j]
    derivatives_into(xt, u, p, cf, sf, cr, sr, aux_scratch, k2)
    for j in range(S_N):
        xt[j] = x[j] + 0.5 * dt_s * k2[j]
    derivatives_into(xt, u, p, cf, sf, cr, sr, aux_scratch, k3)
    for j in range(S_N):
        xt[j] = x[j] + dt_s * k3[j]
    derivatives_into(xt, u, p, cf, sf, cr, sr, aux_scratch, k4)
    for j in range(S_N):
        x[j] += dt_s / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])


@njit(cache=True, error_model="numpy", fastmath=True)
def rk4_step(x, u, dt_s, p, cf, sf, cr, sr, aux, work, aux_scratch):
    """One classical Runge-Kutta step of the model, in place on ``x`` (input held over the step).

    ``aux`` receives the outputs at the start of the step; ``work``/``aux_scratch`` from :func:`rk4_workspace`.
    """
    rk4_step_into(x, u, dt_s, p, cf, sf, cr, sr, aux, work[0], work[1], work[2], work[3], work[4], aux_scratch)


@njit(cache=True)
def initial_state(p, speed_mps):
    """Straight running at ``speed_mps``: wheels rolling without slip, body at rest in its static position."""
    x = np.zeros(S_N)
    x[S_VX] = speed_mps
    for i in range(4):
        rw = p.wheel_radius_f_m if i < 2 else p.wheel_radius_r_m
        x[S_OMEGA + i] = speed_mps / rw
    return x


@njit(cache=True)
def simulate_open_loop(x0, u_table, dt_s, p, cf, sf, cr, sr):
    """RK4 with one input row per step; returns (states (n+1, N), aux (n+1, A_N))."""
    n = u_table.shape[0]
    xs = np.empty((n + 1, S_N))
    auxs = np.zeros((n + 1, A_N))
    x = x0.copy()
    xs[0] = x
    work = np.zeros((5, S_N))
    u_row = np.zeros(u_table.shape[1])
    aux_rows = np.zeros((2, A_N))
    # views without reference counting for the loop (see borrowed_view; the arrays are used again after
    # the loop, so they outlive it), input/output rows copied element-wise: no per-step array views
    xb, ub, cfb, crb = borrowed_view(x), borrowed_view(u_row), borrowed_view(cf), borrowed_view(cr)
    k1, k2, k3 = borrowed_view(work[0]), borrowed_view(work[1]), borrowed_view(work[2])
    k4, xt = borrowed_view(work[3]), borrowed_view(work[4])
    aux, scratch_aux = borrowed_view(aux_rows[0]), borrowed_view(aux_rows[1])
    for i in range(n):
        for j in range(ub.shape[0]):
            ub[j] = u_table[i, j]
        rk4_step_into(xb, ub, dt_s, p, cfb, sf, crb, sr, aux, k1, k2, k3, k4, xt, scratch_aux)
        for j in range(A_N):
            auxs[i, j] = aux[j]
        for j in range(S_N):
            xs[i + 1, j] = xb[j]
    derivatives_into(x, u_row, p, cf, sf, cr, sr, aux_rows[0], work[0])  # outputs at the end (last input)
    auxs[n] = aux_rows[0]
    return xs, auxs


def total_energy_j(x: np.ndarray, p: DoubleTrackParams) -> float:
    """Kinetic (translation, yaw, wheel spin, body heave/roll/pitch) + suspension potential energy, J.

    Potential: springs (ride rate x travel^2 / 2 per wheel), anti-roll bars, and the gravity terms of the
    roll/pitch equations (m_s g arm (cos - 1)). For the conservation test: exact only without damping,
    drag, rolling resistance and tyre slip.
    """
    e = 0.5 * p.mass_kg * (x[S_VX] ** 2 + x[S_VY] ** 2) + 0.5 * p.yaw_inertia_kgm2 * x[S_R] ** 2
    e += 0.5 * p.sprung_mass_kg * x[S_ZD] ** 2 + 0.5 * p.roll_inertia_kgm2 * x[S_ROLLD] ** 2
    e += 0.5 * p.pitch_inertia_kgm2 * x[S_PITCHD] ** 2
    phi, th = x[S_ROLL], x[S_PITCH]
    for i, (xi, yi) in enumerate(((p.a_m, 0.5 * p.track_f_m), (p.a_m, -0.5 * p.track_f_m),
                                  (-p.b_m, 0.5 * p.track_r_m), (-p.b_m, -0.5 * p.track_r_m))):  # fmt: skip
        front = i < 2
        iw = p.wheel_inertia_f_kgm2 if front else p.wheel_inertia_r_kgm2
        k = p.ride_rate_f_n_per_m if front else p.ride_rate_r_n_per_m
        e += 0.5 * iw * x[S_OMEGA + i] ** 2
        travel = -(x[S_Z] + yi * math.sin(phi) - xi * math.sin(th))
        e += 0.5 * k * travel**2
    L = p.a_m + p.b_m
    h_ra = p.roll_center_f_m + (p.roll_center_r_m - p.roll_center_f_m) * p.a_m / L
    e += 0.5 * (p.arb_f_nm_per_rad + p.arb_r_nm_per_rad) * phi**2
    e += p.sprung_mass_kg * G_MPS2 * (p.sprung_cg_height_m - h_ra) * (math.cos(phi) - 1.0)
    e += p.sprung_mass_kg * G_MPS2 * p.sprung_cg_height_m * (math.cos(th) - 1.0)
    return float(e)


def double_track_params(
    vehicle,
    tires=None,
    *,
    with_mz: bool = True,
    air_density_kgpm3: float = 1.2,
    rolling_resistance: float | None = None,
) -> tuple[DoubleTrackParams, tuple]:
    """Parameters and the four tyre arguments ``(cf, sf, cr, sr)`` of ``vehicle`` for the kernels.

    ``tires`` = (front, rear) tyre objects (default: the vehicle's ISO sizes scaled from the 245/40 R18 file).
    Rotor inertia of each drive unit is reflected to the wheels (x gear ratio^2, split over the axle).
    """
    from ..components import suspension as susp
    from ..components.tire import tires_for_vehicle
    from ..components.tire.kernel import placeholder_params

    tf, tr = tires if tires is not None else tires_for_vehicle(vehicle)
    ch = vehicle.chassis
    m = vehicle.mass.test_mass_kg
    L = vehicle.dimensions.wheelbase_m
    ff = vehicle.mass.front_axle_load_frac
    m_us_f, m_us_r = ch.front.unsprung_mass_kg, ch.rear.unsprung_mass_kg
    m_s = m - 2 * (m_us_f + m_us_r)
    h = vehicle.mass.cg_height_m
    r_f, r_r = vehicle.tires.front.dynamic_radius_m, vehicle.tires.rear.dynamic_radius_m
    # sprung CG height from the whole-vehicle CG with the unsprung masses at the wheel centres
    h_s = (m * h - 2 * (m_us_f * r_f + m_us_r * r_r)) / m_s
    iw = {"front": vehicle.mass.wheel_inertia_kgm2, "rear": vehicle.mass.wheel_inertia_kgm2}
    for du in vehicle.drive_units:
        iw[du.axle.value] += du.rotor_inertia_kgm2 * du.gear_ratio**2 / 2.0
    fz_f, fz_r = m * G_MPS2 * ff / 2, m * G_MPS2 * (1 - ff) / 2
    s_kf, s_af = tf.relaxation_lengths_m(fz_f)
    s_kr, s_ar = tr.relaxation_lengths_m(fz_r)
    dummy_c, dummy_s = placeholder_params()
    cf, sf = (tf.array, dummy_s) if tf.kind == 0 else (dummy_c, tf.params)
    cr, sr = (tr.array, dummy_s) if tr.kind == 0 else (dummy_c, tr.params)
    p = DoubleTrackParams(
        mass_kg=m,
        sprung_mass_kg=m_s,
        yaw_inertia_kgm2=ch.yaw_inertia_kgm2,
        roll_inertia_kgm2=ch.roll_inertia_kgm2,
        pitch_inertia_kgm2=ch.pitch_inertia_kgm2,
        a_m=L * (1 - ff),
        b_m=L * ff,
        cg_height_m=h,
        sprung_cg_height_m=h_s,
        track_f_m=vehicle.dimensions.track_front_m,
        track_r_m=vehicle.dimensions.track_rear_m,
        roll_center_f_m=ch.front.roll_center_height_m,
        roll_center_r_m=ch.rear.roll_center_height_m,
        ride_rate_f_n_per_m=susp.ride_rate(ch.front.spring_rate_n_per_m, ch.front.tire_vertical_stiffness_n_per_m),
        ride_rate_r_n_per_m=susp.ride_rate(ch.rear.spring_rate_n_per_m, ch.rear.tire_vertical_stiffness_n_per_m),
        damper_bump_f_ns_per_m=ch.front.damper_bump_ns_per_m,
        damper_bump_r_ns_per_m=ch.rear.damper_bump_ns_per_m,
        damper_rebound_f_ns_per_m=ch.front.damper_rebound_ns_per_m,
        damper_rebound_r_ns_per_m=ch.rear.damper_rebound_ns_per_m,
        arb_f_nm_per_rad=ch.front.anti_roll_bar_nm_per_rad,
        arb_r_nm_per_rad=ch.rear.anti_roll_bar_nm_per_rad,
        unsprung_f_kg=m_us_f,
        unsprung_r_kg=m_us_r,
        wheel_radius_f_m=r_f,
        wheel_radius_r_m=r_r,
        wheel_inertia_f_kgm2=iw["front"],
        wheel_inertia_r_kgm2=iw["rear"],
        camber_gain_f_rad_per_m=ch.front.camber_per_travel_rad_per_m,
        camber_gain_r_rad_per_m=ch.rear.camber_per_travel_rad_per_m,
        toe_gain_f_rad_per_m=ch.front.toe_per_travel_rad_per_m,
        toe_gain_r_rad_per_m=ch.rear.toe_per_travel_rad_per_m,
        sigma_alpha_f_m=s_af,
        sigma_alpha_r_m=s_ar,
        sigma_kappa_f_m=s_kf,
        sigma_kappa_r_m=s_kr,
        cda_m2=vehicle.aero.cda_m2,
        air_density_kgpm3=air_density_kgpm3,
        rolling_resistance=vehicle.tires.rolling_resistance_coefficient
        if rolling_resistance is None
        else rolling_resistance,
        tire_kind_f=int(tf.kind),
        tire_kind_r=int(tr.kind),
        with_mz=with_mz,
    )
    return p, (cf, sf, cr, sr)
