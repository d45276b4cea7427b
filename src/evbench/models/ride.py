"""Ride models: quarter car (2-DOF) and the 7-DOF full car of seed 002 (eqs. 1-27), SI units.

Full car coordinates (ISO 8855: x forward, y left, z up; all about static equilibrium): body heave z_b at the
sprung-mass CG, roll phi (+ left side up), pitch theta (+ nose down), and four wheel heaves z_u (FL, FR, RL, RR).
Body corner heave (seed 002 eqs. 1-4): z_s,i = z_b + y_i phi - x_i theta, with x_i = +a (front) / -b (rear)
from the CG and y_i = +-track/2. Per corner (eqs. 5-20): suspension force on the body
F_i = k_s (z_u - z_s) + c (dz_u - dz_s) [+ anti-roll bar] [+ actuator u_i], tyre force
F_t = k_t (z_r - z_u) + c_t (dz_r - dz_u). Equations of motion (eqs. 21-27): m_s z_b'' = sum F_i,
I_xx phi'' = sum y_i F_i, I_yy theta'' = -sum x_i F_i, m_u z_u'' = F_t - F_i.

Deviations from seed 002, all optional: the seed uses the total vehicle mass in eq. 21 and ignores anti-roll
bars and tyre damping; here the body is the sprung mass (total minus four unsprung masses), anti-roll bars
(roll moment k_arb * (delta_l - delta_r) / t^2 per axle) and tyre damping are options, dampers may be
asymmetric (bump when the wheel moves up relative to the body), and the tyre may lift off (total tyre force
>= 0). The linear model (symmetric mean damping, no lift-off) exposes its state-space matrices.
The seat output is the body (floor) acceleration under the driver's seat; seat-cushion dynamics are left out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from numba import njit

from ..components.hydraulic_actuator import actuator_force_rate, spool_rate
from ..core.errors import InputError
from ..core.units import G_MPS2

FL, FR, RL, RR = range(4)
CORNERS = ("fl", "fr", "rl", "rr")

# generalised coordinates and the state vector of the time-domain kernel
Q_HEAVE, Q_ROLL, Q_PITCH, Q_WHEEL = 0, 1, 2, 3  # wheels occupy Q_WHEEL .. Q_WHEEL + 3
N_Q = 7
S_POS, S_VEL, S_FORCE, S_SPOOL = 0, N_Q, 2 * N_Q, 2 * N_Q + 4
N_STATE = 2 * N_Q + 8
STATE_NAMES = ("heave_m", "roll_rad", "pitch_rad", "wheel_fl_m", "wheel_fr_m", "wheel_rl_m", "wheel_rr_m")

# rows of the packed corner-parameter array and entries of the packed body array
# (inverse masses and k_arb / t^2 are precomputed: divisions dominate the kernel's cost otherwise)
CP_KS, CP_CB, CP_CR, CP_KT, CP_CT, CP_INV_MU, CP_X, CP_Y, CP_FZ0 = range(9)
BP_INV_MS, BP_INV_IXX, BP_INV_IYY, BP_ARB_F, BP_ARB_R, BP_SEAT_X, BP_SEAT_Y = range(7)

# actuator modes of the kernel
ACT_NONE, ACT_IDEAL, ACT_HYDRAULIC, ACT_SEMI_ACTIVE = 0, 1, 2, 3

# output columns of the kernel (time history)
O_HEAVE, O_ROLL, O_PITCH, O_HEAVE_VEL, O_ROLL_RATE, O_PITCH_RATE = range(6)
O_HEAVE_ACC, O_ROLL_ACC, O_PITCH_ACC, O_SEAT_ACC = range(6, 10)
O_TRAVEL, O_TIRE, O_ACT_FORCE, O_ACT_POWER, O_WHEEL = 10, 14, 18, 22, 26  # 4 columns each
N_OUT = 30


def _positive(name: str, value: float) -> None:
    if not (isinstance(value, float | int) and math.isfinite(value) and value > 0):
        raise InputError(f"{name} = {value} must be a finite number > 0", field=name)


def _nonnegative(name: str, value: float) -> None:
    if not (isinstance(value, float | int) and math.isfinite(value) and value >= 0):
        raise InputError(f"{name} = {value} must be a finite number >= 0", field=name)


@dataclass(frozen=True)
class QuarterCarParams:
    """Quarter car: sprung corner mass on spring + damper, unsprung mass on the tyre (SI)."""

    sprung_mass_kg: float
    unsprung_mass_kg: float
    spring_n_per_m: float
    damper_ns_per_m: float
    tire_stiffness_n_per_m: float
    tire_damping_ns_per_m: float = 0.0

    def __post_init__(self) -> None:
        for n in ("sprung_mass_kg", "unsprung_mass_kg", "spring_n_per_m", "tire_stiffness_n_per_m"):
            _positive(n, getattr(self, n))
        _nonnegative("damper_ns_per_m", self.damper_ns_per_m)
        _nonnegative("tire_damping_ns_per_m", self.tire_damping_ns_per_m)


def _four(name: str, value) -> tuple[float, float, float, float]:
    v = tuple(float(x) for x in np.broadcast_to(np.asarray(value, dtype=float), (4,)))
    return v  # type: ignore[return-value]


@dataclass(frozen=True)
class FullCarParams:
    """7-DOF full car (seed 002); per-corner tuples are ordered FL, FR, RL, RR (scalars are broadcast)."""

    sprung_mass_kg: float
    roll_inertia_kgm2: float
    pitch_inertia_kgm2: float
    cg_to_front_axle_m: float
    cg_to_rear_axle_m: float
    track_front_m: float
    track_rear_m: float
    spring_n_per_m: tuple[float, ...]
    damper_bump_ns_per_m: tuple[float, ...]
    damper_rebound_ns_per_m: tuple[float, ...]
    tire_stiffness_n_per_m: tuple[float, ...]
    unsprung_mass_kg: tuple[float, ...]
    tire_damping_ns_per_m: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
    anti_roll_bar_front_nm_per_rad: float = 0.0
    anti_roll_bar_rear_nm_per_rad: float = 0.0
    seat_x_from_cg_m: float = 0.0  # + forward of the CG
    seat_y_m: float = 0.0  # + left
    name: str = "full car"
    notes: dict[str, str] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        for n in ("spring_n_per_m", "damper_bump_ns_per_m", "damper_rebound_ns_per_m", "tire_stiffness_n_per_m",
                  "unsprung_mass_kg", "tire_damping_ns_per_m"):  # fmt: skip
            object.__setattr__(self, n, _four(n, getattr(self, n)))
        for n in ("sprung_mass_kg", "roll_inertia_kgm2", "pitch_inertia_kgm2", "cg_to_front_axle_m",
                  "cg_to_rear_axle_m", "track_front_m", "track_rear_m"):  # fmt: skip
            _positive(n, getattr(self, n))
        for n in ("spring_n_per_m", "tire_stiffness_n_per_m", "unsprung_mass_kg"):
            for c, v in zip(CORNERS, getattr(self, n), strict=True):
                _positive(f"{n}[{c}]", v)
        for n in ("damper_bump_ns_per_m", "damper_rebound_ns_per_m", "tire_damping_ns_per_m"):
            for c, v in zip(CORNERS, getattr(self, n), strict=True):
                _nonnegative(f"{n}[{c}]", v)
        _nonnegative("anti_roll_bar_front_nm_per_rad", self.anti_roll_bar_front_nm_per_rad)
        _nonnegative("anti_roll_bar_rear_nm_per_rad", self.anti_roll_bar_rear_nm_per_rad)

    def with_changes(self, **changes) -> FullCarParams:
        """Validated copy with some fields replaced."""
        return replace(self, **changes)

    @property
    def wheelbase_m(self) -> float:
        """Wheelbase a + b, m."""
        return self.cg_to_front_axle_m + self.cg_to_rear_axle_m

    @property
    def corner_x_m(self) -> np.ndarray:
        """Longitudinal corner positions from the CG (+ forward), m."""
        a, b = self.cg_to_front_axle_m, self.cg_to_rear_axle_m
        return np.array([a, a, -b, -b])

    @property
    def corner_y_m(self) -> np.ndarray:
        """Lateral corner positions (+ left), m."""
        tf, tr = self.track_front_m / 2, self.track_rear_m / 2
        return np.array([tf, -tf, tr, -tr])

    @property
    def damper_mean_ns_per_m(self) -> np.ndarray:
        """Mean of bump and rebound damping per corner (linear model), N s/m."""
        return 0.5 * (np.array(self.damper_bump_ns_per_m) + np.array(self.damper_rebound_ns_per_m))

    @property
    def static_sprung_corner_mass_kg(self) -> np.ndarray:
        """Sprung mass carried by each corner at rest (body CG on the centre line), kg."""
        a, b, L = self.cg_to_front_axle_m, self.cg_to_rear_axle_m, self.wheelbase_m
        front, rear = self.sprung_mass_kg * b / L / 2, self.sprung_mass_kg * a / L / 2
        return np.array([front, front, rear, rear])

    @property
    def static_tire_load_n(self) -> np.ndarray:
        """Static tyre load per corner (sprung share + unsprung mass) x g, N."""
        return (self.static_sprung_corner_mass_kg + np.array(self.unsprung_mass_kg)) * G_MPS2

    @property
    def total_mass_kg(self) -> float:
        """Sprung plus the four unsprung masses, kg."""
        return self.sprung_mass_kg + float(sum(self.unsprung_mass_kg))

    def corner_array(self) -> np.ndarray:
        """Packed per-corner parameters for the kernel (rows ``CP_*``)."""
        return np.array([self.spring_n_per_m, self.damper_bump_ns_per_m, self.damper_rebound_ns_per_m,
                         self.tire_stiffness_n_per_m, self.tire_damping_ns_per_m, 1.0 / np.array(self.unsprung_mass_kg),
                         self.corner_x_m, self.corner_y_m, self.static_tire_load_n], dtype=float)  # fmt: skip

    def body_array(self) -> np.ndarray:
        """Packed body parameters for the kernel (entries ``BP_*``)."""
        return np.array([1.0 / self.sprung_mass_kg, 1.0 / self.roll_inertia_kgm2, 1.0 / self.pitch_inertia_kgm2,
                         self.anti_roll_bar_front_nm_per_rad / self.track_front_m**2,
                         self.anti_roll_bar_rear_nm_per_rad / self.track_rear_m**2,
                         self.seat_x_from_cg_m, self.seat_y_m])  # fmt: skip

    def quarter_car(self, corner: int = FL) -> QuarterCarParams:
        """Quarter car of one corner (static sprung share, mean damping)."""
        return QuarterCarParams(float(self.static_sprung_corner_mass_kg[corner]), self.unsprung_mass_kg[corner],
                                self.spring_n_per_m[corner], float(self.damper_mean_ns_per_m[corner]),
                                self.tire_stiffness_n_per_m[corner], self.tire_damping_ns_per_m[corner])  # fmt: skip


# ----------------------------------------------------------------------------------------------------------
# linear models: state-space matrices and frequency responses
# ----------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LinearRideModel:
    """dx/dt = A x + B u, y = C x + D u with named states, inputs and outputs.

    Inputs are the road elevations z_r, their rates dz_r/dt (one per wheel) and, for the full car, the
    actuator forces u (on the body +, on the wheel -).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]

    def output_index(self, name: str) -> int:
        """Row of output ``name``."""
        return self.output_names.index(name)

    def frequency_response(self, frequency_hz: np.ndarray, road_phasor: np.ndarray | None = None) -> np.ndarray:
        """Complex response of every output to a unit road displacement, shape (n_f, n_out).

        ``road_phasor`` (n_f, n_wheels) or (n_wheels,) gives each wheel's road input relative to the unit
        reference (e.g. exp(-j w tau) for the rear axle); default: all wheels in phase. The rate inputs
        are j w times the displacement inputs.
        """
        f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        n_w = sum(1 for n in self.input_names if n.startswith("road_z_"))
        ph = np.ones((f.size, n_w), complex) if road_phasor is None else np.broadcast_to(road_phasor, (f.size, n_w))
        n_x = self.A.shape[0]
        out = np.empty((f.size, self.C.shape[0]), complex)
        for k, fk in enumerate(f):
            jw = 2j * math.pi * fk
            u = np.zeros(self.B.shape[1], complex)
            u[:n_w] = ph[k]
            u[n_w : 2 * n_w] = jw * ph[k]
            x = np.linalg.solve(jw * np.eye(n_x) - self.A, self.B @ u)
            out[k] = self.C @ x + self.D @ u
        return out

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A, 1/s."""
        return np.linalg.eigvals(self.A)

    def is_stable(self) -> bool:
        """All eigenvalues strictly in the left half plane (or at the rigid-body origin within 1e-9)."""
        return bool(np.all(self.eigenvalues().real < 1e-9))


def quarter_car_state_space(p: QuarterCarParams) -> LinearRideModel:
    """Quarter car, states (z_s, z_u, dz_s, dz_u); inputs (z_r, dz_r); outputs below."""
    ms, mu, k, c, kt, ct = (p.sprung_mass_kg, p.unsprung_mass_kg, p.spring_n_per_m, p.damper_ns_per_m,
                            p.tire_stiffness_n_per_m, p.tire_damping_ns_per_m)  # fmt: skip
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [-k / ms, k / ms, -c / ms, c / ms],
                  [k / mu, -(k + kt) / mu, c / mu, -(c + ct) / mu]], dtype=float)  # fmt: skip
    B = np.array([[0, 0], [0, 0], [0, 0], [kt / mu, ct / mu]], dtype=float)
    C = np.vstack([A[2], np.array([1.0, 0, 0, 0]), np.array([-1.0, 1, 0, 0]), np.array([0, -kt, 0, -ct])])
    D = np.vstack([B[2], [0, 0], [0, 0], [kt, ct]])
    return LinearRideModel(A, B, C, D, ("z_s_m", "z_u_m", "dz_s_mps", "dz_u_mps"), ("road_z_m", "road_dz_mps"),
                           ("body_accel_mps2", "body_displacement_m", "suspension_travel_m", "tire_load_n"))  # fmt: skip


def quarter_car_natural_frequencies_hz(p: QuarterCarParams) -> tuple[float, float]:
    """Undamped body and wheel-hop frequencies from det(K - w^2 M) = 0 (closed form), Hz."""
    ms, mu, k, kt = p.sprung_mass_kg, p.unsprung_mass_kg, p.spring_n_per_m, p.tire_stiffness_n_per_m
    bq = ms * (k + kt) + mu * k
    disc = math.sqrt(bq * bq - 4 * ms * mu * k * kt)
    w1 = math.sqrt((bq - disc) / (2 * ms * mu))
    w2 = math.sqrt((bq + disc) / (2 * ms * mu))
    return w1 / (2 * math.pi), w2 / (2 * math.pi)


def quarter_car_transmissibility(p: QuarterCarParams, frequency_hz: np.ndarray) -> np.ndarray:
    """|z_s / z_r| of the quarter car in closed form (no tyre damping term needed: it is included)."""
    w = 2 * math.pi * np.asarray(frequency_hz, dtype=float)
    jw = 1j * w
    ks = p.spring_n_per_m + jw * p.damper_ns_per_m
    kt = p.tire_stiffness_n_per_m + jw * p.tire_damping_ns_per_m
    den = (ks - w**2 * p.sprung_mass_kg) * (ks + kt - w**2 * p.unsprung_mass_kg) - ks**2
    return np.abs(ks * kt / den)


def _matrices(p: FullCarParams) -> tuple[np.ndarray, ...]:
    """Mass, damping, stiffness, road stiffness/damping input and actuator input matrices of the 7-DOF car."""
    x, y = p.corner_x_m, p.corner_y_m
    T = np.column_stack([np.ones(4), y, -x])  # body corner heave = T @ (z_b, phi, theta), eqs. 1-4
    E = np.hstack([-T, np.eye(4)])  # suspension travel z_u - z_s = E @ q
    ks, cs = np.diag(p.spring_n_per_m), np.diag(p.damper_mean_ns_per_m)
    karb = np.zeros((4, 4))
    for (l, r), k_arb, t in (((FL, FR), p.anti_roll_bar_front_nm_per_rad, p.track_front_m),
                             ((RL, RR), p.anti_roll_bar_rear_nm_per_rad, p.track_rear_m)):  # fmt: skip
        kk = k_arb / t**2
        karb[np.ix_([l, r], [l, r])] += np.array([[kk, -kk], [-kk, kk]])
    kt, ct = np.array(p.tire_stiffness_n_per_m), np.array(p.tire_damping_ns_per_m)
    M = np.diag([p.sprung_mass_kg, p.roll_inertia_kgm2, p.pitch_inertia_kgm2, *p.unsprung_mass_kg])
    K = E.T @ (ks + karb) @ E
    C = E.T @ cs @ E
    K[3:, 3:] += np.diag(kt)
    C[3:, 3:] += np.diag(ct)
    Kr = np.vstack([np.zeros((3, 4)), np.diag(kt)])
    Cr = np.vstack([np.zeros((3, 4)), np.diag(ct)])
    Gu = -E.T  # generalised force of actuator forces u (body +, wheel -)
    return M, C, K, Kr, Cr, Gu, T, E


FULL_CAR_OUTPUTS = (
    "heave_accel_mps2", "roll_accel_radps2", "pitch_accel_radps2", "seat_accel_mps2",
    "heave_m", "roll_rad", "pitch_rad", "heave_vel_mps", "roll_rate_radps", "pitch_rate_radps",
    *(f"travel_{c}_m" for c in CORNERS), *(f"tire_load_{c}_n" for c in CORNERS),
)  # fmt: skip


def full_car_state_space(p: FullCarParams) -> LinearRideModel:
    """Linear 7-DOF model (mean damping, no lift-off): x = (q, dq/dt), u = (z_r[4], dz_r[4], F_act[4])."""
    M, C, K, Kr, Cr, Gu, T, E = _matrices(p)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((N_Q, N_Q)), np.eye(N_Q)], [-Mi @ K, -Mi @ C]])
    B = np.vstack([np.zeros((N_Q, 12)), Mi @ np.hstack([Kr, Cr, Gu])])
    n_x, n_u = 2 * N_Q, 12
    rows_c, rows_d = [], []
    seat = np.array([1.0, p.seat_y_m, -p.seat_x_from_cg_m])
    acc_c, acc_d = A[N_Q : N_Q + 3], B[N_Q : N_Q + 3]
    rows_c += list(acc_c) + [seat @ acc_c]
    rows_d += list(acc_d) + [seat @ acc_d]
    for i in range(3):  # heave, roll, pitch
        r = np.zeros(n_x)
        r[i] = 1
        rows_c.append(r)
        rows_d.append(np.zeros(n_u))
    for i in range(3):  # rates
        r = np.zeros(n_x)
        r[N_Q + i] = 1
        rows_c.append(r)
        rows_d.append(np.zeros(n_u))
    for i in range(4):  # travel, + bump
        rows_c.append(np.r_[E[i], np.zeros(N_Q)])
        rows_d.append(np.zeros(n_u))
    kt, ct = np.array(p.tire_stiffness_n_per_m), np.array(p.tire_damping_ns_per_m)
    for i in range(4):  # dynamic tyre load kt (z_r - z_u) + ct (dz_r - dz_u)
        r = np.zeros(n_x)
        r[Q_WHEEL + i], r[N_Q + Q_WHEEL + i] = -kt[i], -ct[i]
        d = np.zeros(n_u)
        d[i], d[4 + i] = kt[i], ct[i]
        rows_c.append(r)
        rows_d.append(d)
    inputs = (*(f"road_z_{c}_m" for c in CORNERS), *(f"road_dz_{c}_mps" for c in CORNERS),
              *(f"actuator_{c}_n" for c in CORNERS))  # fmt: skip
    states = (*STATE_NAMES, *(f"d_{n[:-2]}_per_s" for n in STATE_NAMES))
    return LinearRideModel(A, B, np.array(rows_c), np.array(rows_d), states, inputs, FULL_CAR_OUTPUTS)


@dataclass(frozen=True)
class Mode:
    """One undamped natural mode: frequency, dominant coordinate and kinetic-energy shares."""

    frequency_hz: float
    dominant: str
    body_share: float
    heave_share: float


def natural_modes(p: FullCarParams) -> list[Mode]:
    """Undamped modes of the 7-DOF car (generalised eigenproblem K v = w^2 M v), sorted by frequency."""
    from scipy.linalg import eigh

    M, _, K, *_ = _matrices(p)
    w2, v = eigh(K, M)
    modes = []
    for k in range(N_Q):
        e = np.diag(M) * v[:, k] ** 2
        e = e / e.sum()
        modes.append(Mode(math.sqrt(max(w2[k], 0.0)) / (2 * math.pi), STATE_NAMES[int(np.argmax(e))],
                          float(e[:3].sum()), float(e[0])))  # fmt: skip
    return sorted(modes, key=lambda m: m.frequency_hz)


def body_bounce_and_wheel_hop_hz(p: FullCarParams) -> tuple[float, float]:
    """Body bounce (mode with the largest heave share) and wheel hop (lowest wheel-dominated mode), Hz."""
    modes = natural_modes(p)
    bounce = max(modes, key=lambda m: m.heave_share).frequency_hz
    wheel = min(m.frequency_hz for m in modes if m.body_share < 0.5)
    return bounce, wheel


# ----------------------------------------------------------------------------------------------------------
# time domain: nonlinear 7-DOF kernel (RK4, fixed step) with optional actuators
# ----------------------------------------------------------------------------------------------------------


@njit(cache=True, inline="always", error_model="numpy")
def _corner_forces(x, zr, zrd, cp, bp, act_mode, gain, force_gain, semi_c, remove_damper, asymmetric, liftoff,
                   fsusp, ftire, fact, fdes):  # fmt: skip
    """Suspension force on the body, tyre force on the wheel, actuator force and desired force per corner."""
    for i in range(4):
        zs = x[S_POS + Q_HEAVE] + cp[CP_Y, i] * x[S_POS + Q_ROLL] - cp[CP_X, i] * x[S_POS + Q_PITCH]
        vs = x[S_VEL + Q_HEAVE] + cp[CP_Y, i] * x[S_VEL + Q_ROLL] - cp[CP_X, i] * x[S_VEL + Q_PITCH]
        zu = x[S_POS + Q_WHEEL + i]
        vu = x[S_VEL + Q_WHEEL + i]
        rel_v = vu - vs  # + = compression (bump)
        if asymmetric:
            c = cp[CP_CB, i] if rel_v > 0.0 else cp[CP_CR, i]
        else:
            c = 0.5 * (cp[CP_CB, i] + cp[CP_CR, i])
        f = cp[CP_KS, i] * (zu - zs)
        if not remove_damper:
            f += c * rel_v
        fsusp[i] = f
        ft = cp[CP_KT, i] * (zr[i] - zu) + cp[CP_CT, i] * (zrd[i] - vu)
        if liftoff and ft < -cp[CP_FZ0, i]:
            ft = -cp[CP_FZ0, i]
        ftire[i] = ft
    # anti-roll bars: roll moment k_arb (delta_l - delta_r) / t^2 as equal and opposite corner forces
    for ax in range(2):
        l, r = 2 * ax, 2 * ax + 1
        k_arb_t2 = bp[BP_ARB_F] if ax == 0 else bp[BP_ARB_R]  # k_arb / t^2
        if k_arb_t2 > 0.0:
            dl = x[S_POS + Q_WHEEL + l] - (x[S_POS] + cp[CP_Y, l] * x[S_POS + 1] - cp[CP_X, l] * x[S_POS + 2])
            dr = x[S_POS + Q_WHEEL + r] - (x[S_POS] + cp[CP_Y, r] * x[S_POS + 1] - cp[CP_X, r] * x[S_POS + 2])
            f_arb = k_arb_t2 * (dl - dr)
            fsusp[l] += f_arb
            fsusp[r] -= f_arb
    # desired actuator forces: linear state feedback u_d = -G x_mech (controller built in control/)
    for i in range(4):
        s = 0.0
        if act_mode != ACT_NONE:
            for j in range(2 * N_Q):
                s -= gain[i, j] * x[j]
        fdes[i] = s
    for i in range(4):
        if act_mode == ACT_NONE:
            fact[i] = 0.0
        elif act_mode == ACT_IDEAL:
            fact[i] = fdes[i]
        elif act_mode == ACT_HYDRAULIC:
            fact[i] = x[S_FORCE + i]
        else:  # semi-active damper: c_var = clip(u_d / v_rel, c_min, c_max), force always dissipative
            vs = x[S_VEL] + cp[CP_Y, i] * x[S_VEL + 1] - cp[CP_X, i] * x[S_VEL + 2]
            rel_v = x[S_VEL + Q_WHEEL + i] - vs
            c_var = semi_c[0, i]
            if abs(rel_v) > 1e-9:
                c_req = fdes[i] / rel_v
                if c_req > c_var:
                    c_var = min(c_req, semi_c[1, i])
            fact[i] = c_var * rel_v


@njit(cache=True, inline="always", error_model="numpy")
def _derivatives(x, zr, zrd, cp, bp, act_mode, gain, force_gain, semi_c, act_p, remove_damper, asymmetric,
                 liftoff, dx, fsusp, ftire, fact, fdes):  # fmt: skip
    _corner_forces(x, zr, zrd, cp, bp, act_mode, gain, force_gain, semi_c, remove_damper, asymmetric, liftoff,
                   fsusp, ftire, fact, fdes)  # fmt: skip
    fz = 0.0
    mx = 0.0
    my = 0.0
    for i in range(4):
        fb = fsusp[i] + fact[i]
        fz += fb
        mx += cp[CP_Y, i] * fb  # seed 002 eq. 22
        my -= cp[CP_X, i] * fb  # seed 002 eq. 23 (theta + nose down)
        dx[S_VEL + Q_WHEEL + i] = (ftire[i] - fb) * cp[CP_INV_MU, i]  # eqs. 24-27
    dx[S_VEL + Q_HEAVE] = fz * bp[BP_INV_MS]  # eq. 21
    dx[S_VEL + Q_ROLL] = mx * bp[BP_INV_IXX]
    dx[S_VEL + Q_PITCH] = my * bp[BP_INV_IYY]
    for j in range(N_Q):
        dx[S_POS + j] = x[S_VEL + j]
    for i in range(4):
        if act_mode == ACT_HYDRAULIC:
            vs = x[S_VEL] + cp[CP_Y, i] * x[S_VEL + 1] - cp[CP_X, i] * x[S_VEL + 2]
            rod_v = vs - x[S_VEL + Q_WHEEL + i]
            dx[S_FORCE + i] = actuator_force_rate(x[S_FORCE + i], x[S_SPOOL + i], rod_v, act_p)
            # inner force-tracking loop (seed 002 §3.2, 2nd inner loop): valve command P (F_d - F_A)
            dx[S_SPOOL + i] = spool_rate(x[S_SPOOL + i], force_gain * (fdes[i] - x[S_FORCE + i]), act_p)
        else:
            dx[S_FORCE + i] = 0.0
            dx[S_SPOOL + i] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _kernel_body(dt_s, zr, zrd, cp, bp, act_mode, gain, force_gain, semi_c, act_p, remove_damper, asymmetric,
                 liftoff, out):  # fmt: skip
    """RK4 integration with step dt over the road samples zr, zrd (n, 4); fills ``out`` (n, N_OUT).

    One call site of the right-hand side (stage loop) keeps the inlined code, and the compile time, small.
    Returns the number of valid steps (n on success; smaller if the state diverged).
    """
    n = zr.shape[0]
    n_s = N_STATE if act_mode == ACT_HYDRAULIC else 2 * N_Q  # actuator states only when used
    x = np.zeros(N_STATE)
    kk = np.zeros((4, N_STATE))
    xt = np.zeros(N_STATE)
    dx = np.zeros(N_STATE)
    fs = np.zeros(4)
    ft = np.zeros(4)
    fa = np.zeros(4)
    fd = np.zeros(4)
    zs_in = np.zeros(4)
    zd_in = np.zeros(4)
    for step in range(n):
        bad = False
        for j in range(n_s):
            if not math.isfinite(x[j]) or (j < S_FORCE and abs(x[j]) > 10.0):
                bad = True
        last = step == n - 1
        for st in range(4):
            # stage state and road sample (RK4: t, t + dt/2 twice, t + dt; road linear between samples)
            if st == 0:
                for j in range(n_s):
                    xt[j] = x[j]
            else:
                h = dt_s if st == 3 else 0.5 * dt_s
                for j in range(n_s):
                    xt[j] = x[j] + h * kk[st - 1, j]
            for i in range(4):
                if st == 0:
                    zs_in[i] = zr[step, i]
                    zd_in[i] = zrd[step, i]
                elif st == 3:
                    zs_in[i] = zr[step + 1, i]
                    zd_in[i] = zrd[step + 1, i]
                else:
                    zs_in[i] = 0.5 * (zr[step, i] + zr[step + 1, i])
                    zd_in[i] = 0.5 * (zrd[step, i] + zrd[step + 1, i])
            _derivatives(xt, zs_in, zd_in, cp, bp, act_mode, gain, force_gain, semi_c, act_p, remove_damper,
                         asymmetric, liftoff, dx, fs, ft, fa, fd)  # fmt: skip
            for j in range(n_s):
                kk[st, j] = dx[j]
            if st == 0:  # record outputs at the current state
                for j in range(3):
                    out[step, O_HEAVE + j] = x[S_POS + j]
                    out[step, O_HEAVE_VEL + j] = x[S_VEL + j]
                    out[step, O_HEAVE_ACC + j] = dx[S_VEL + j]
                out[step, O_SEAT_ACC] = dx[S_VEL] + bp[BP_SEAT_Y] * dx[S_VEL + 1] - bp[BP_SEAT_X] * dx[S_VEL + 2]
                for i in range(4):
                    zs = x[S_POS] + cp[CP_Y, i] * x[S_POS + 1] - cp[CP_X, i] * x[S_POS + 2]
                    vs = x[S_VEL] + cp[CP_Y, i] * x[S_VEL + 1] - cp[CP_X, i] * x[S_VEL + 2]
                    out[step, O_TRAVEL + i] = x[S_POS + Q_WHEEL + i] - zs
                    out[step, O_TIRE + i] = ft[i]
                    out[step, O_ACT_FORCE + i] = fa[i]
                    out[step, O_ACT_POWER + i] = fa[i] * (vs - x[S_VEL + Q_WHEEL + i])
                    out[step, O_WHEEL + i] = x[S_POS + Q_WHEEL + i]
                if bad:
                    return step
                if last:
                    break
        if last:
            break
        for j in range(n_s):
            x[j] += dt_s / 6.0 * (kk[0, j] + 2.0 * kk[1, j] + 2.0 * kk[2, j] + kk[3, j])
    return n


@njit(cache=True, error_model="numpy")
def _kernel_passive(dt_s, zr, zrd, cp, bp, gain, force_gain, semi_c, act_p, remove_damper, asymmetric, liftoff, out):
    return _kernel_body(dt_s, zr, zrd, cp, bp, ACT_NONE, gain, force_gain, semi_c, act_p, remove_damper,
                        asymmetric, liftoff, out)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _kernel_ideal(dt_s, zr, zrd, cp, bp, gain, force_gain, semi_c, act_p, remove_damper, asymmetric, liftoff, out):
    return _kernel_body(dt_s, zr, zrd, cp, bp, ACT_IDEAL, gain, force_gain, semi_c, act_p, remove_damper,
                        asymmetric, liftoff, out)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _kernel_hydraulic(dt_s, zr, zrd, cp, bp, gain, force_gain, semi_c, act_p, remove_damper, asymmetric, liftoff,
                      out):  # fmt: skip
    return _kernel_body(dt_s, zr, zrd, cp, bp, ACT_HYDRAULIC, gain, force_gain, semi_c, act_p, remove_damper,
                        asymmetric, liftoff, out)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _kernel_semi_active(dt_s, zr, zrd, cp, bp, gain, force_gain, semi_c, act_p, remove_damper, asymmetric, liftoff,
                        out):  # fmt: skip
    return _kernel_body(dt_s, zr, zrd, cp, bp, ACT_SEMI_ACTIVE, gain, force_gain, semi_c, act_p, remove_damper,
                        asymmetric, liftoff, out)  # fmt: skip


_KERNELS = {ACT_NONE: _kernel_passive, ACT_IDEAL: _kernel_ideal, ACT_HYDRAULIC: _kernel_hydraulic,
            ACT_SEMI_ACTIVE: _kernel_semi_active}  # fmt: skip


def simulate_full_car_kernel(dt_s, zr, zrd, cp, bp, act_mode, gain, force_gain, semi_c, act_p, remove_damper,
                             asymmetric, liftoff, out) -> int:  # fmt: skip
    """RK4 integration with step dt over the road samples zr, zrd (n, 4); fills ``out`` (n, N_OUT).

    Dispatches to a kernel compiled for the actuator mode (the mode is a compile-time constant there: a
    runtime mode costs ~3x in the hot loop). Returns the number of valid steps (n, or less if diverged).
    """
    return int(_KERNELS[int(act_mode)](float(dt_s), zr, zrd, cp, bp, gain, float(force_gain), semi_c, act_p,
                                       bool(remove_damper), bool(asymmetric), bool(liftoff), out))  # fmt: skip


def foh_discretisation(A: np.ndarray, B: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact discretisation for inputs linear between samples (first-order hold).

    x[k+1] = Phi x[k] + Gamma1 u[k] + Gamma2 (u[k+1] - u[k]), from the exponential of the augmented matrix
    [[A, B, 0], [0, 0, I/dt], [0, 0, 0]] dt.
    """
    from scipy.linalg import expm

    n, m = A.shape[0], B.shape[1]
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n] = A * dt_s
    M[:n, n : n + m] = B * dt_s
    M[n : n + m, n + m :] = np.eye(m)
    E = expm(M)
    return E[:n, :n], E[:n, n : n + m], E[:n, n + m :]


@njit(cache=True)
def simulate_discrete_kernel(phi, gamma1, gamma2, c_out, d_out, zr, zrd):
    """x[k+1] = Phi x[k] + Gamma1 u[k] + Gamma2 (u[k+1] - u[k]), x[0] = 0, u = (z_r, dz_r), zr and zrd (4, n).

    Returns y = C x + D u, shape (n, n_out).
    """
    n = zr.shape[1]
    n_x = phi.shape[0]
    n_out = c_out.shape[0]
    x = np.zeros(n_x)
    xn = np.zeros(n_x)
    u0 = np.zeros(8)
    du = np.zeros(8)
    y = np.zeros((n, n_out))
    for k in range(n):
        for j in range(4):
            u0[j] = zr[j, k]
            u0[4 + j] = zrd[j, k]
        for i in range(n_out):
            acc = 0.0
            for j in range(n_x):
                acc += c_out[i, j] * x[j]
            for j in range(8):
                acc += d_out[i, j] * u0[j]
            y[k, i] = acc
        if k == n - 1:
            break
        for j in range(4):
            du[j] = zr[j, k + 1] - u0[j]
            du[4 + j] = zrd[j, k + 1] - u0[4 + j]
        for i in range(n_x):
            acc = 0.0
            for j in range(n_x):
                acc += phi[i, j] * x[j]
            for j in range(8):
                acc += gamma1[i, j] * u0[j] + gamma2[i, j] * du[j]
            xn[i] = acc
        for i in range(n_x):
            x[i] = xn[i]
    return y


def kernel_output_matrices(p: FullCarParams) -> tuple[np.ndarray, np.ndarray]:
    """C (N_OUT, 14) and D (N_OUT, 8) giving the kernel's output columns of the linear passive model."""
    ss = full_car_state_space(p)
    C = np.zeros((N_OUT, 2 * N_Q))
    D = np.zeros((N_OUT, 8))
    rows = {O_HEAVE_ACC: "heave_accel_mps2", O_ROLL_ACC: "roll_accel_radps2", O_PITCH_ACC: "pitch_accel_radps2",
            O_SEAT_ACC: "seat_accel_mps2", O_HEAVE: "heave_m", O_ROLL: "roll_rad", O_PITCH: "pitch_rad",
            O_HEAVE_VEL: "heave_vel_mps", O_ROLL_RATE: "roll_rate_radps", O_PITCH_RATE: "pitch_rate_radps"}  # fmt: skip
    for i, c in enumerate(CORNERS):
        rows[O_TRAVEL + i] = f"travel_{c}_m"
        rows[O_TIRE + i] = f"tire_load_{c}_n"
    for col, name in rows.items():
        r = ss.output_index(name)
        C[col] = ss.C[r]
        D[col] = ss.D[r, :8]
    for i in range(4):
        C[O_WHEEL + i, Q_WHEEL + i] = 1.0
    return C, D


@lru_cache(maxsize=64)
def _linear_discrete(p: FullCarParams, dt_s: float) -> tuple[np.ndarray, ...]:
    ss = full_car_state_space(p)
    phi, g1, g2 = foh_discretisation(ss.A, ss.B[:, :8], dt_s)
    C, D = kernel_output_matrices(p)
    return phi, g1, g2, C, D


def simulate_linear_full_car(
    p: FullCarParams, road_z_m: np.ndarray, road_dz_mps: np.ndarray, dt_s: float
) -> np.ndarray:
    """Linear passive 7-DOF (mean damping, no lift-off) by exact FOH discretisation; kernel output columns.

    Same outputs as :func:`simulate_full_car_kernel` (actuator columns zero); road inputs (4, n). The
    discretisation is cached per (parameters, step).
    """
    phi, g1, g2, C, D = _linear_discrete(p, float(dt_s))
    return simulate_discrete_kernel(phi, g1, g2, C, D, np.asarray(road_z_m, float), np.asarray(road_dz_mps, float))


@njit(cache=True)
def simulate_lti_kernel(A, B, u, dt_s):
    """RK4 of dx/dt = A x + B u(t) with inputs u (n, n_u) sampled at the steps; returns x (n, n_x)."""
    n = u.shape[0]
    n_x = A.shape[0]
    xs = np.zeros((n, n_x))
    x = np.zeros(n_x)
    for step in range(n - 1):
        xs[step] = x
        u0 = u[step]
        u1 = u[step + 1]
        um = 0.5 * (u0 + u1)
        k1 = A @ x + B @ u0
        k2 = A @ (x + 0.5 * dt_s * k1) + B @ um
        k3 = A @ (x + 0.5 * dt_s * k2) + B @ um
        k4 = A @ (x + dt_s * k3) + B @ u1
        x = x + dt_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    xs[n - 1] = x
    return xs


def simulate_quarter_car(p: QuarterCarParams, road_z_m: np.ndarray, road_dz_mps: np.ndarray, dt_s: float) -> dict:
    """Time response of the quarter car to a sampled road; returns named channels (SI)."""
    ss = quarter_car_state_space(p)
    u = np.ascontiguousarray(np.vstack([road_z_m, road_dz_mps]).T, dtype=float)
    xs = simulate_lti_kernel(ss.A, ss.B, u, float(dt_s))
    y = xs @ ss.C.T + u @ ss.D.T
    return {name: y[:, i] for i, name in enumerate(ss.output_names)}
