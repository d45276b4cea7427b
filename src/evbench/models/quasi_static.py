"""Quasi-static steady-state cornering of a double-track vehicle (the fast check model of the design layer).

Used by the chassis adaption and the concept studies: for a list of lateral accelerations on a constant
radius (ISO 4138 constant-radius variant), it solves the steady state algebraically instead of simulating it:

* axle side forces from the moment balance F_yf = (m a_y b - M_z)/l, F_yr = (m a_y a + M_z)/l with the
  tyres' aligning moments M_z (drive forces neglected);
* sprung-mass roll about the roll axis with the gravity term, split over the axles by their series
  (suspension + reduced tyre) roll stiffness exactly as in the design model of Angerer et al. (2019)
  (:func:`evbench.models.roll.roll_stiffness_budget`); masses and CG from
  :class:`evbench.models.body.MassGeometry`, plus the roll-centre (link) and unsprung load transfer
  -> per-wheel vertical loads (a lifted wheel is clipped at zero);
* roll steer: toe change = toe gain x suspension travel (outer wheel compresses by phi_S t/2);
* tyres: Magic Formula (symmetric copy of the vehicle's tyres), one slip angle per axle solved so
  that the two wheels' side forces sum to the axle force; the self-aligning torques enter the yaw balance
  (they shift side force to the front axle, as in the double-track model); camber to ground = body roll
  plus the kinematic camber gain on the travel, as in the double-track model;
* rolling resistance f_R F_z at every contact patch: with the lateral load transfer the outer wheels drag
  more, a yaw moment -f_R t dF_z per axle (:func:`rolling_resistance_yaw_moment_nm`; the double-track model
  has it through its per-wheel rolling-resistance torque);
* steering: delta = l/R + alpha_f - alpha_r - delta_roll_steer_f + delta_roll_steer_r, delta_H = i_s delta.

The understeer gradient is the least-squares slope of (delta - l/R) over the linear range
a_y <= ``LINEAR_RANGE_MPS2`` (Angerer et al. (2019), Fig. 3: curves compared up to 5 m/s^2;
ISO 4138 linear range).

``speed_kmh`` / ``speed_mps``: the same steady states at the condition of the ISO 4138 constant-speed test
(the double track's ramp steer, 100 km/h), with exact angles and the second-order terms that the circle
leaves out (:mod:`evbench.models.quasi_static_speed`: pitch from the sideslip's forward acceleration, the
steered wheels' forces turned by the steer angle, the combined slip of the drive force). The default stays the circle: it is the condition of
the chassis adaption's calibration (Angerer et al. 2019).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.arguments import flat_floats
from ..core.errors import InputError
from ..core.result import Status
from ..core.units import G_MPS2, KMH_PER_MPS
from ..params.vehicle import Vehicle
from . import quasi_static_speed as qss
from .body import MassGeometry
from .roll import roll_stiffness_budget

LINEAR_RANGE_MPS2 = 4.0  # upper end of the linear range used for the gradients
LINEAR_RANGE_START_MPS2 = 0.5
DEFAULT_RADIUS_M = 100.0
# the axle forces include the tyres' aligning moments (pneumatic trail), solved by fixed-point iteration
ALIGNING_ITERATIONS = 3
_ALPHA_GRID = np.linspace(0.0, 0.30, 601)


@dataclass(frozen=True)
class SteadyStateCurve:
    """Steady-state cornering results over lateral acceleration (named channels, SI)."""

    name: str
    radius_m: float
    lateral_accel_mps2: np.ndarray
    road_wheel_angle_rad: np.ndarray
    steering_wheel_angle_rad: np.ndarray
    roll_angle_rad: np.ndarray
    slip_angle_front_rad: np.ndarray
    slip_angle_rear_rad: np.ndarray
    wheel_load_n: np.ndarray  # (n, 4) FL, FR, RL, RR in a left turn (left = inner)
    max_lateral_accel_mps2: float
    status: Status  # OK, or LIMITED when the tyres' limit ends the curve early
    message: str
    # constant-speed test: L r / v_x per point (None on a circle, where l/R is constant)
    kinematic_steer_rad: np.ndarray | None = None

    @property
    def understeer_gradient_rad_per_mps2(self) -> float:
        """Slope of the road-wheel angle beyond Ackermann over the linear range, rad/(m/s^2)."""
        ay = self.lateral_accel_mps2
        sel = (ay >= LINEAR_RANGE_START_MPS2 - 1e-9) & (ay <= LINEAR_RANGE_MPS2 + 1e-9)
        excess = self.road_wheel_angle_rad - (0.0 if self.kinematic_steer_rad is None else self.kinematic_steer_rad)
        return float(np.polyfit(ay[sel], excess[sel], 1)[0])

    @property
    def roll_gradient_rad_per_mps2(self) -> float:
        """Slope of the body roll angle over the linear range, rad/(m/s^2)."""
        ay = self.lateral_accel_mps2
        sel = (ay >= LINEAR_RANGE_START_MPS2 - 1e-9) & (ay <= LINEAR_RANGE_MPS2 + 1e-9)
        return float(np.polyfit(ay[sel], self.roll_angle_rad[sel], 1)[0])

    @property
    def metrics(self) -> dict[str, float]:
        """Understeer and roll gradient (deg/g), max lateral acceleration (m/s^2)."""
        return {
            "understeer_gradient_deg_per_g": math.degrees(self.understeer_gradient_rad_per_mps2) * G_MPS2,
            "roll_gradient_deg_per_g": math.degrees(self.roll_gradient_rad_per_mps2) * G_MPS2,
            "max_lateral_accel_mps2": self.max_lateral_accel_mps2,
        }

    def to_dataframe(self):
        """One row per lateral acceleration."""
        import pandas as pd

        return pd.DataFrame(
            {
                "lateral_accel_mps2": self.lateral_accel_mps2,
                "steering_wheel_angle_deg": np.degrees(self.steering_wheel_angle_rad),
                "road_wheel_angle_deg": np.degrees(self.road_wheel_angle_rad),
                "roll_angle_deg": np.degrees(self.roll_angle_rad),
                "slip_angle_front_deg": np.degrees(self.slip_angle_front_rad),
                "slip_angle_rear_deg": np.degrees(self.slip_angle_rear_rad),
            }
        )


def _axle_slip(tire, fz_outer, fz_inner, force_n, camber_rad=None, kappa=(0.0, 0.0)) -> np.ndarray:
    """Slip angle (positive, rad) at which the two wheels' side forces sum to ``force_n``; NaN beyond the peak.

    ``camber_rad``: inclination of both wheels (ISO, per acceleration point), default 0; ``kappa``: slip
    ratios of the (outer, inner) wheel per point (combined slip), default free rolling."""
    n = force_n.shape[0]
    a = np.broadcast_to(_ALPHA_GRID, (n, _ALPHA_GRID.size))
    fo = np.broadcast_to(fz_outer[:, None], a.shape)
    fi = np.broadcast_to(fz_inner[:, None], a.shape)
    gam = np.broadcast_to((np.zeros(n) if camber_rad is None else camber_rad)[:, None], a.shape).ravel()
    k_o, k_i = (k if np.isscalar(k) else np.repeat(np.asarray(k, float), _ALPHA_GRID.size) for k in kappa)
    fy = np.asarray(tire.forces(fo.ravel(), k_o, -a.ravel(), gam).fy_n).reshape(a.shape)
    fy_i = np.asarray(tire.forces(np.maximum(fi, 1e-3).ravel(), k_i, -a.ravel(), gam).fy_n).reshape(a.shape)
    fy = fy + fy_i * (fi > 1.0)
    out = np.full(n, np.nan)
    for j in range(n):
        row = fy[j]
        k_peak = int(np.argmax(row))
        if force_n[j] > row[k_peak]:
            continue
        k = int(np.searchsorted(row[: k_peak + 1], force_n[j]))
        if k == 0:
            out[j] = 0.0
            continue
        f0, f1 = row[k - 1], row[k]
        out[j] = _ALPHA_GRID[k - 1] + (force_n[j] - f0) / max(f1 - f0, 1e-12) * (_ALPHA_GRID[k] - _ALPHA_GRID[k - 1])
    return out


def _axle_mz(tire, fz_inner, fz_outer, alpha, camber_rad, kappa=(0.0, 0.0)) -> np.ndarray:
    """Aligning moment of an axle's two wheels at slip angle ``alpha`` (left turn, yaw axis up), N m;
    ``kappa``: slip ratios of the (outer, inner) wheel, default free rolling."""
    mz_i, mz = qss.wheel_pair(tire, fz_inner, fz_outer, alpha, camber_rad, kappa, "mz_nm")
    return mz + mz_i


def _symmetric(tire):
    return tire.symmetric() if hasattr(tire, "symmetric") else tire


def symmetric_tyres(vehicle: Vehicle, tires=None) -> dict:
    """Symmetric copies of ``tires`` = (front, rear), default the vehicle's own, keyed by axle."""
    from ..components.tire import tires_for_vehicle

    tf, tr = tires if tires is not None else tires_for_vehicle(vehicle)
    return {"front": _symmetric(tf), "rear": _symmetric(tr)}


def rolling_resistance_yaw_moment_nm(rolling_resistance: float, track_m: float, transfer_n: np.ndarray) -> np.ndarray:
    """Yaw moment (N m, yaw axis up) of the rolling resistance of an axle's two wheels in a left turn.

    Each wheel's rolling resistance force is f_R F_z at its contact patch; with the lateral load transfer
    ``transfer_n`` (outer wheel F_z,s + dF_z, inner F_z,s - dF_z) the outer wheel drags more, so the axle
    gives M = -f_R t dF_z (against the turn). The double-track model has the same moment from its
    per-wheel rolling-resistance torque f_R F_z R_e.
    """
    return -rolling_resistance * track_m * np.asarray(transfer_n, float)


def _axle_state(vehicle, g: MassGeometry, budget: dict, axle: str, ay: np.ndarray, phi: np.ndarray):
    """Outer/inner wheel loads (N) and the outer wheel's roll steer (rad) of ``axle`` on the curve."""
    key = axle[0]
    a = getattr(vehicle.chassis, axle)
    t = g.track_m(axle)
    r_w = g.wheel_radius_front_m if axle == "front" else g.wheel_radius_rear_m
    m_axle = budget[f"axle_{key}"] * phi
    link = g.sprung_axle_kg(axle) * ay * a.roll_center_height_m
    dfz = (m_axle + link + 2 * g.unsprung_kg(axle) * ay * r_w) / t
    static = g.static_wheel_load_n(axle)
    travel = m_axle / budget[f"susp_{key}"] * t / 2  # outer-wheel suspension travel (bump +)
    # both wheels steer into the turn per toe-in
    return static + dfz, np.maximum(static - dfz, 0.0), a.toe_per_travel_rad_per_m * travel


# terms of the steady state that the understeer budget switches on one after the other
TERMS = ("load_transfer", "camber", "aligning_moments", "rolling_resistance", "roll_steer")


def solve_steady_state(
    vehicle: Vehicle, tyre: dict, ay: np.ndarray, terms=TERMS, *, speed_mps: float | None = None
) -> dict:
    """Axle slip angles (rad), roll steer (rad), wheel loads (N) and axle aligning moments (N m) at the
    lateral accelerations ``ay`` (m/s^2, left turn), with the effects named in ``terms`` (default: all of
    :data:`TERMS`).

    Without ``load_transfer`` every wheel keeps its static load; without ``camber`` the wheels stay upright;
    without ``aligning_moments`` or ``rolling_resistance`` their yaw moments are left out of the balance;
    without ``roll_steer`` the toe gain is ignored. ``speed_mps``: the steady states of the constant-speed
    test at that speed (m/s) instead of small angles on a circle, adding the keys ``delta`` (road-wheel
    angle, rad), ``kinematic`` (L r / v_x, rad), ``ax`` (a_x = -r v_y, m/s^2) and ``drive_n``; only then
    can ``terms`` hold :data:`SECOND_ORDER_TERMS` (see :mod:`~evbench.models.quasi_static_speed`). Keys:
    ``alpha``, ``steer_roll``, ``fz`` ((inner, outer) per axle), ``mz`` (per axle), ``phi`` (roll, rad).
    """
    g = MassGeometry.from_vehicle(vehicle)
    m, L, m_s = g.mass_kg, g.wheelbase_m, g.sprung_mass_kg
    budget = roll_stiffness_budget(vehicle)
    arm, c_tot = budget["roll_arm_m"], budget["total"]
    # Angerer et al. (2019), eqs. 21-22: M_s = m_s arm (a_y + g phi), phi = M_s / c_tot
    phi = m_s * arm * ay / (1.0 - m_s * G_MPS2 * arm / c_tot) / c_tot
    fz, alpha, steer_roll, camber, mz_axle = {}, {}, {}, {}, {}
    for axle in ("front", "rear"):
        fo, fi, steer = _axle_state(vehicle, g, budget, axle, ay, phi)
        if "load_transfer" not in terms:
            fo = fi = np.full_like(ay, g.static_wheel_load_n(axle))
        fz[axle] = (fi, fo)
        steer_roll[axle] = steer if "roll_steer" in terms else np.zeros_like(ay)
        # camber to ground of both wheels, as in the double-track model: body roll plus the kinematic camber
        # gain on the suspension travel +-phi t/2 (ISO sign: the same on both wheels of the axle)
        gain = getattr(vehicle.chassis, axle).camber_per_travel_rad_per_m
        camber[axle] = phi * (1.0 + gain * 0.5 * g.track_m(axle)) if "camber" in terms else np.zeros_like(ay)
    m_rr = np.zeros_like(ay)
    if "rolling_resistance" in terms:
        f_rr = vehicle.tires.rolling_resistance_coefficient
        for ax in ("front", "rear"):
            m_rr = m_rr + rolling_resistance_yaw_moment_nm(f_rr, g.track_m(ax), 0.5 * (fz[ax][1] - fz[ax][0]))
    test = None if speed_mps is None else qss.ConstantSpeed(vehicle, g, float(speed_mps), ay, terms)
    if test is None and set(terms) & set(qss.SECOND_ORDER_TERMS):
        raise InputError(f"terms {qss.SECOND_ORDER_TERMS} need the test speed", field="speed_mps")
    n_iter = ALIGNING_ITERATIONS if "aligning_moments" in terms else 1
    mz = np.zeros_like(ay)
    for _ in range(n_iter if test is None else qss.ITERATIONS):
        # yaw balance with the tyres' aligning moments and the rolling resistance (and at the test speed the
        # second-order terms): F_yf a - F_yr b + M_z + M_rr (+ M_steered) = 0, F_yf + F_yr = m a_y
        m_2 = 0.0 if test is None else test.yaw_moment_nm
        axle_force = {"front": (m * ay * g.b_m - mz - m_rr - m_2) / L, "rear": (m * ay * g.a_m + mz + m_rr + m_2) / L}
        loads = fz if test is None else test.loads(fz)
        if test is not None:
            axle_force["front"] = test.front_tyre_force_n(axle_force["front"])
        for axle in ("front", "rear"):
            fi, fo = loads[axle]
            kappa = (0.0, 0.0) if test is None else test.kappa[axle]
            alpha[axle] = _axle_slip(tyre[axle], fo, fi, axle_force[axle], camber[axle], kappa)
            mz_axle[axle] = _axle_mz(tyre[axle], *loads[axle], alpha[axle], camber[axle], kappa)
        if "aligning_moments" in terms:
            mz = mz_axle["front"] + mz_axle["rear"]
        if test is not None:
            test.update(tyre, loads, alpha, steer_roll, camber)
    out = {"alpha": alpha, "steer_roll": steer_roll, "fz": fz if test is None else loads, "mz": mz_axle, "phi": phi}
    if test is not None:
        out.update(test.channels())
    return out


MOST_POINTS = 10_000  # lateral accelerations of one curve


def _lateral_accels(value: object) -> np.ndarray:
    """``value`` (m/s^2, a number or flat list) as a float array; one-line InputError naming
    ``lateral_accel_mps2`` unless 1 to :data:`MOST_POINTS` finite numbers from 0 (left turn) to
    :data:`~evbench.models.quasi_static_speed.MOST_ACCEL_MPS2`; between the car's limit and that, the curve
    ends (LIMITED)."""
    ay = flat_floats(value, "lateral_accel_mps2", "lateral accelerations", "m/s^2", MOST_POINTS)
    bad = ay[~(np.isfinite(ay) & (ay >= 0.0) & (ay <= qss.MOST_ACCEL_MPS2))]
    if bad.size:
        raise InputError(
            f"{bad[0]:g} m/s^2; accepted: lateral accelerations 0-{qss.MOST_ACCEL_MPS2:.1f} m/s^2 (a left turn, "
            "up to 2 g)",
            field="lateral_accel_mps2",
        )
    return ay


def check_speed(vehicle: Vehicle, speed_kmh: object, ay_mps2: float) -> None:
    """One-line InputError naming ``speed_kmh`` (km/h) unless the constant-speed test of ``vehicle`` is
    possible at it up to ``ay_mps2`` (m/s^2): :func:`~evbench.models.quasi_static_speed.check_test_speed`."""
    g = MassGeometry.from_vehicle(vehicle)
    qss.check_test_speed(speed_kmh, g.wheelbase_m, g.b_m, ay_mps2, vehicle.id)


def steady_state_cornering(
    vehicle: Vehicle,
    lateral_accel_mps2: np.ndarray | None = None,
    *,
    radius_m: float = DEFAULT_RADIUS_M,
    tires=None,
    name: str | None = None,
    speed_kmh: float | None = None,
) -> SteadyStateCurve:
    """Quasi-static constant-radius cornering (left turn) of ``vehicle`` at each lateral acceleration (m/s^2).

    ``speed_kmh``: instead the ISO 4138 constant-speed test at that speed (km/h; the ramp steer's is
    :data:`~evbench.models.quasi_static_speed.ISO_4138_SPEED_KMH`), with exact angles and the terms of
    :data:`~evbench.models.quasi_static_speed.SECOND_ORDER_TERMS` (``radius_m`` unused, ``radius_m`` of the
    curve NaN, ``kinematic_steer_rad`` = L r / v_x subtracted by the gradient). Beyond the tyres' limit the
    curve ends (``status`` LIMITED, ``message`` names the acceleration); never NaN in the returned channels.
    """
    ay = np.arange(0.25, 12.01, 0.25) if lateral_accel_mps2 is None else _lateral_accels(lateral_accel_mps2)
    speed = None
    if speed_kmh is not None:
        check_speed(vehicle, speed_kmh, float(np.max(ay)))
        speed = speed_kmh / KMH_PER_MPS
    terms = TERMS if speed is None else (*TERMS, *qss.SECOND_ORDER_TERMS)
    st = solve_steady_state(vehicle, symmetric_tyres(vehicle, tires), ay, terms, speed_mps=speed)
    alpha, steer_roll, fz, phi = st["alpha"], st["steer_roll"], st["fz"], st["phi"]
    L = vehicle.dimensions.wheelbase_m
    ok = np.isfinite(alpha["front"]) & np.isfinite(alpha["rear"])
    n_ok = int(np.argmin(ok)) if not ok.all() else ok.size
    sl = slice(0, n_ok)
    if speed is None:
        delta = L / radius_m + alpha["front"] - alpha["rear"] - steer_roll["front"] + steer_roll["rear"]
    else:
        delta, radius_m = st["delta"], math.nan
    status, msg = (Status.OK, "")
    if n_ok < ay.size:
        status, msg = Status.LIMITED, f"steady state not reachable above a_y = {ay[max(n_ok - 1, 0)]:.2f} m/s^2"
        if n_ok == 0:
            msg = f"steady state not reachable at a_y = {ay[0]:.2f} m/s^2 (the first asked)"
    loads = np.stack([fz["front"][0], fz["front"][1], fz["rear"][0], fz["rear"][1]], axis=1)
    return SteadyStateCurve(
        name=name or vehicle.id,
        radius_m=radius_m,
        lateral_accel_mps2=ay[sl],
        road_wheel_angle_rad=delta[sl],
        steering_wheel_angle_rad=vehicle.chassis.steering_ratio * delta[sl],
        roll_angle_rad=phi[sl],
        slip_angle_front_rad=alpha["front"][sl],
        slip_angle_rear_rad=alpha["rear"][sl],
        wheel_load_n=loads[sl],
        max_lateral_accel_mps2=float(ay[n_ok - 1]) if n_ok else 0.0,
        status=status,
        message=msg,
        kinematic_steer_rad=None if speed is None else st["kinematic"][sl],
    )


def equivalent_single_track(vehicle: Vehicle, curve: SteadyStateCurve, tires=None):
    """Linear single-track model whose understeer gradient equals the curve's (front cornering stiffness
    adjusted; rear kept at the static-load value) — the transient (Bode) fallback of the studies."""
    from .single_track import LinearSingleTrack

    lst = LinearSingleTrack.from_vehicle(vehicle, tires)
    eg = curve.understeer_gradient_rad_per_mps2
    m, L, a, b = lst.mass_kg, lst.wheelbase_m, lst.a_m, lst.b_m
    cr = lst.cornering_stiffness_rear_n_per_rad
    # EG = m/L (b/C_f - a/C_r) -> C_f = b / (EG L/m + a/C_r)
    cf = b / (eg * L / m + a / cr)
    return lst._replace(cornering_stiffness_front_n_per_rad=cf)
