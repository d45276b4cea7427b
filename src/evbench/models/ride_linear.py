"""Linear time-invariant ride models: the state-space container and its exact and RK4 integrators (SI).

Shared by the quarter car (:mod:`evbench.models.quarter_car`) and the linear 7-DOF full car
(:mod:`evbench.models.full_car_linear`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit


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

    def derivatives(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """f(x, u) = A x + B u (state units per second)."""
        return self.A @ np.asarray(x, dtype=float) + self.B @ np.asarray(u, dtype=float)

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
