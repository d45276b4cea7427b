"""Linear 7-DOF full car (mean damping, no lift-off): matrices, state space, modes, exact time solution (SI).

Equations of Abu Bakar et al. (2014), eqs. 1-27, written as M q'' + C q' + K q = K_r z_r + C_r dz_r + G_u u with
q = (z_b, phi, theta, z_u,fl .. z_u,rr); see :mod:`evbench.models.full_car` for coordinates and sign rules.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .full_car import (
    CORNERS,
    FL,
    FR,
    N_OUT,
    N_Q,
    O_HEAVE,
    O_HEAVE_ACC,
    O_HEAVE_VEL,
    O_PITCH,
    O_PITCH_ACC,
    O_PITCH_RATE,
    O_ROLL,
    O_ROLL_ACC,
    O_ROLL_RATE,
    O_SEAT_ACC,
    O_TIRE,
    O_TRAVEL,
    O_WHEEL,
    Q_WHEEL,
    RL,
    RR,
    STATE_NAMES,
    FullCarParams,
)
from .ride_linear import LinearRideModel, foh_discretisation, simulate_discrete_kernel

FULL_CAR_OUTPUTS = (
    "heave_accel_mps2",
    "roll_accel_radps2",
    "pitch_accel_radps2",
    "seat_accel_mps2",
    "heave_m",
    "roll_rad",
    "pitch_rad",
    "heave_vel_mps",
    "roll_rate_radps",
    "pitch_rate_radps",
    *(f"travel_{c}_m" for c in CORNERS),
    *(f"tire_load_{c}_n" for c in CORNERS),
)


def corner_geometry(p: FullCarParams) -> tuple[np.ndarray, np.ndarray]:
    """T (4, 3): body corner heave = T @ (z_b, phi, theta) (eqs. 1-4); E (4, 7): suspension travel z_u - z_s = E @ q."""
    x, y = p.corner_x_m, p.corner_y_m
    T = np.column_stack([np.ones(4), y, -x])
    E = np.hstack([-T, np.eye(4)])
    return T, E


def _matrices(p: FullCarParams) -> tuple[np.ndarray, ...]:
    """Mass, damping, stiffness, road stiffness/damping input and actuator input matrices of the 7-DOF car."""
    T, E = corner_geometry(p)
    ks, cs = np.diag(p.spring_n_per_m), np.diag(p.damper_mean_ns_per_m)
    karb = np.zeros((4, 4))
    for (l, r), k_arb, t in (
        ((FL, FR), p.anti_roll_bar_front_nm_per_rad, p.track_front_m),
        ((RL, RR), p.anti_roll_bar_rear_nm_per_rad, p.track_rear_m),
    ):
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


def _unit_row(n: int, i: int) -> np.ndarray:
    r = np.zeros(n)
    r[i] = 1
    return r


def full_car_state_space(p: FullCarParams) -> LinearRideModel:
    """Linear 7-DOF model (mean damping, no lift-off): x = (q, dq/dt), u = (z_r[4], dz_r[4], F_act[4])."""
    M, C, K, Kr, Cr, Gu, T, E = _matrices(p)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((N_Q, N_Q)), np.eye(N_Q)], [-Mi @ K, -Mi @ C]])
    B = np.vstack([np.zeros((N_Q, 12)), Mi @ np.hstack([Kr, Cr, Gu])])
    n_x, n_u = 2 * N_Q, 12
    seat = np.array([1.0, p.seat_y_m, -p.seat_x_from_cg_m])
    acc_c, acc_d = A[N_Q : N_Q + 3], B[N_Q : N_Q + 3]
    rows_c = [*acc_c, seat @ acc_c]
    rows_d = [*acc_d, seat @ acc_d]
    rows_c += [_unit_row(n_x, i) for i in range(3)]  # heave, roll, pitch
    rows_c += [_unit_row(n_x, N_Q + i) for i in range(3)]  # their rates
    rows_c += [np.r_[E[i], np.zeros(N_Q)] for i in range(4)]  # travel, + bump
    rows_d += [np.zeros(n_u) for _ in range(10)]
    kt, ct = np.array(p.tire_stiffness_n_per_m), np.array(p.tire_damping_ns_per_m)
    for i in range(4):  # dynamic tyre load kt (z_r - z_u) + ct (dz_r - dz_u)
        r = np.zeros(n_x)
        r[Q_WHEEL + i], r[N_Q + Q_WHEEL + i] = -kt[i], -ct[i]
        d = np.zeros(n_u)
        d[i], d[4 + i] = kt[i], ct[i]
        rows_c.append(r)
        rows_d.append(d)
    inputs = (
        *(f"road_z_{c}_m" for c in CORNERS),
        *(f"road_dz_{c}_mps" for c in CORNERS),
        *(f"actuator_{c}_n" for c in CORNERS),
    )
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
        f_hz = math.sqrt(max(w2[k], 0.0)) / (2 * math.pi)
        modes.append(Mode(f_hz, STATE_NAMES[int(np.argmax(e))], float(e[:3].sum()), float(e[0])))
    return sorted(modes, key=lambda m: m.frequency_hz)


def body_bounce_and_wheel_hop_hz(p: FullCarParams) -> tuple[float, float]:
    """Body bounce (mode with the largest heave share) and wheel hop (lowest wheel-dominated mode), Hz."""
    modes = natural_modes(p)
    bounce = max(modes, key=lambda m: m.heave_share).frequency_hz
    wheel = min(m.frequency_hz for m in modes if m.body_share < 0.5)
    return bounce, wheel


_OUTPUT_COLUMNS = {
    O_HEAVE_ACC: "heave_accel_mps2",
    O_ROLL_ACC: "roll_accel_radps2",
    O_PITCH_ACC: "pitch_accel_radps2",
    O_SEAT_ACC: "seat_accel_mps2",
    O_HEAVE: "heave_m",
    O_ROLL: "roll_rad",
    O_PITCH: "pitch_rad",
    O_HEAVE_VEL: "heave_vel_mps",
    O_ROLL_RATE: "roll_rate_radps",
    O_PITCH_RATE: "pitch_rate_radps",
    **{O_TRAVEL + i: f"travel_{c}_m" for i, c in enumerate(CORNERS)},
    **{O_TIRE + i: f"tire_load_{c}_n" for i, c in enumerate(CORNERS)},
}


def kernel_output_matrices(p: FullCarParams) -> tuple[np.ndarray, np.ndarray]:
    """C (N_OUT, 14) and D (N_OUT, 8) giving the kernel's output columns of the linear passive model."""
    ss = full_car_state_space(p)
    C = np.zeros((N_OUT, 2 * N_Q))
    D = np.zeros((N_OUT, 8))
    for col, name in _OUTPUT_COLUMNS.items():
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

    Same outputs as :func:`evbench.models.full_car_kernel.simulate_full_car_kernel` (actuator columns zero);
    road inputs (4, n). The discretisation is cached per (parameters, step).
    """
    phi, g1, g2, C, D = _linear_discrete(p, float(dt_s))
    return simulate_discrete_kernel(phi, g1, g2, C, D, np.asarray(road_z_m, float), np.asarray(road_dz_mps, float))
