"""One numba entry point for every tyre model, used by the vehicle models' time-step loops.

``kind``: :data:`MAGIC_FORMULA` (coefficient array ``c``, see :mod:`.indices`), :data:`LINEAR` or :data:`QUADRATIC` (parameters
tuple ``s`` = :class:`SimpleTireParams`). All return (Fx, Fy, Mz) in N, N m, ISO W-axis (see
``magic_formula``), for forward rolling.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
from numba import njit, types
from numba.extending import intrinsic

from .coefficients import NEUTRAL, make_coefficients
from .magic_formula import mf_forces_fast


@intrinsic
def _f64_pointer(typingctx, address):
    """Integer address -> float64 pointer (for :func:`borrowed_view`)."""
    sig = types.CPointer(types.float64)(types.uintp)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.float64)))

    return sig, codegen


@njit(cache=True, inline="always")
def borrowed_view(c):
    """A view of the 1-D float64 array ``c`` without a reference count (hot loops only).

    Every array that is passed to a compiled function or bound to a new name costs two atomic
    reference-count updates; for the coefficient arrays handed to :func:`tire_forces` four times per
    model evaluation that was ~20 % of a double-track run. The view must not outlive ``c``: use it only
    inside the call that received ``c``.
    """
    return numba.carray(_f64_pointer(c.ctypes.data), c.shape[0])


MAGIC_FORMULA = 0
LINEAR = 1
QUADRATIC = 2


class SimpleTireParams(NamedTuple):
    """Parameters of the linear and quadratic tyres (SI; ``mu`` only limits the quadratic tyre)."""

    cornering_stiffness_per_load_per_rad: float  # linear: C_alpha = k Fz
    slip_stiffness_per_load: float  # both: C_kappa = k Fz
    quad_a1_per_rad: float  # seed 003 eq. 5 coefficient a1 (1/rad)
    quad_a2_per_n_rad: float  # seed 003 eq. 5 coefficient a2 (1/(N rad))
    mu: float
    pneumatic_trail_m: float
    relaxation_length_m: float


def placeholder_params() -> tuple:
    """(MF coefficients, simple parameters) placeholders for the unused argument of :func:`tire_forces`."""
    c = make_coefficients(NEUTRAL | {"FNOMIN": 4000.0, "UNLOADED_RADIUS": 0.3, "NOMPRES": 1.0, "INFLPRES": 1.0})
    return np.array(c, dtype=np.float64), SimpleTireParams(1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5)


@njit(cache=True, fastmath=True)
def tire_forces(kind, c, s, fz, kappa, alpha, gamma, vx, mirror, with_mz):
    """(Fx, Fy, Mz) of a tyre of model ``kind``; MF uses coefficients ``c``, the others ``s``."""
    if fz <= 0.0:
        return 0.0, 0.0, 0.0
    if kind == MAGIC_FORMULA:
        return mf_forces_fast(c, fz, kappa, alpha, gamma, mirror, with_mz)
    fx = s.slip_stiffness_per_load * fz * kappa
    if kind == LINEAR:
        fy = -s.cornering_stiffness_per_load_per_rad * fz * alpha
    else:
        # seed 003 eq. 5 as printed: F_y = (-a1 Fz + a2 Fz^2) alpha in the seed's convention (F_y with the
        # sign of alpha); ISO: F_y = -(...) alpha. Limited to mu Fz (our addition, documented).
        fy = -(-s.quad_a1_per_rad * fz + s.quad_a2_per_n_rad * fz * fz) * alpha
        lim = s.mu * fz
        fy = min(max(fy, -lim), lim)
        fx = min(max(fx, -lim), lim)
    return fx, fy, -s.pneumatic_trail_m * fy
