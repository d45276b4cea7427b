"""Automatic chassis parameterisation of a concept (seed 000 §3.4-3.6, Angerer et al. 2019).

``design_chassis(vehicle, targets) -> (Vehicle, DesignReport)`` designs springs, dampers, roll centres,
anti-roll bars and camber/toe kinematics from the vehicle's mass, load split, CG height, tracks, unsprung
masses and tyres, so that concepts with different powertrains are compared on equally well-designed chassis.
The design depends only on those inputs (never on the previous chassis), so it is idempotent.

The seed's equations are garbled in the text; each step below is reconstructed from the physics and the
reconstruction is written next to the code (``# seed 000 eq. N``). Summary of the reconstruction:

* eqs. 1-7 (springs): total body frequency w^2 = (c_f + c_r)/m_s, axle frequencies w_i^2 = c_i/m_s,i,
  sprung load factor lam = m_s,f/m_s -> w^2 = lam w_f^2 + (1 - lam) w_r^2 (eq. 4); ratio w_r = i_w w_f (eq. 5)
  -> w_f = w / sqrt(lam + (1 - lam) i_w^2). The corner rate is solved so that the *undamped quarter car*
  (sprung corner mass, unsprung mass, tyre) has its body mode at w_i exactly (assumption: the seed's [28]
  uses a one-mass model; with the wheel mass and the tyre in series the quarter-car body mode is what a
  ride model measures).
* eqs. 8-11 (dampers): D = (d_f + d_r) / (2 sqrt((c_f + c_r) m_s)), D_i = d_i / (2 sqrt(c_i m_s,i)) with
  D_r = i_D D_f -> D_f = D sqrt(c m_s) / (sqrt(c_f m_s,f) + i_D sqrt(c_r m_s,r)); c are ride rates.
* eqs. 12-15: rebound/compression ratio k = d_reb/d_comp, mean d = (d_reb + d_comp)/2
  -> d_comp = 2 d/(1 + k), d_reb = 2 d k/(1 + k).
* eqs. 16-24 (anti-roll bars): roll moment about the roll axis M_s = m_s a_y (h_s - h_RC) (eqs. 16-17; the
  roll-centre share m_s a_y h_RC goes through the links); tyre roll stiffness k_t t^2/2 reduced by
  (h_s - h_RC)/h_s because the tyres also carry the link share (eq. 18); axle suspension roll stiffness
  k_w t^2/2 + c_ARB (eq. 19) in series with the tyre (eq. 20); moment balance with the gravity term
  (c_f + c_r) phi = M_s + m_s g (h_s - h_RC) phi (eqs. 21-22) and phi = grad a_y (eq. 23)
  -> c_f + c_r = m_s (h_s - h_RC) (1/grad + g) (eq. 24).
* eqs. 25-27 (front/rear bar split): i_ARB = c_ARB,f / c_ARB,r = 4 - 30 (lam - 0.5) for lam >= 0.5 (i = 1 at
  lam = 0.6 and above: "no further weakening of the front axle needed"), 4 - 50 (lam - 0.5) below 0.5 (the
  seed's steeper slope for rear-heavy cars); lam is the static front axle load fraction. The mass term of
  eq. 26 is not recoverable from the text and is left out (the rule is mass-independent here).
* Table 2 camber: p1 scaled by t_ref/t (same camber change per roll angle at any track, t_ref = 1.7 m);
  static p0 reported (the chassis parameters have no static camber field).
* eqs. 29-34 (toe): required extra steer (ku1 - ku2) a_y (eq. 29) from front roll steer
  delta_kin = p1_toe s_f a_y (eq. 30), s_f = suspension travel per a_y from the roll (eq. 31: body roll
  grad a_y, of which the fraction c_f/c_S,f is suspension deflection; the seed uses the body roll) ->
  p1_toe = (ku2 - ku1)/s_f (eqs. 32-33); ku2 from the single-track model (eq. 34) with the front axle
  cornering stiffness multiplied by k_s = 0.94 (assumption on where k_s enters). Because a constant k_s
  does not hold across load splits on a model with load transfer, the default ``understeer_model`` is
  ``quasi_static``: ku2 is evaluated on the quasi-static double-track steady state instead (the seed's
  "k_s determined" per configuration); ``single_track`` reproduces the seed's analytic route.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

from pydantic import Field
from scipy.optimize import brentq

from ..components import suspension as susp
from ..core.errors import InputError
from ..core.units import G_MPS2
from ..models.roll import front_roll_travel_per_accel, series
from ..params.base import Frozen, PositiveFloat
from ..params.vehicle import Vehicle

LARGE_ROLL_STEER_RAD_PER_M = 0.1  # |toe gain| above which the report warns (about 6 deg/m; assumption)
DESIGNED_NOTE = "designed: seed 000 chassis adaption ({target})"


class UndersteerModel(StrEnum):
    """Model on which the toe kinematics meet the reference understeer gradient ku1 (eqs. 29-34).

    ``single_track``: the seed's analytic single-track model with the constant correction k_s (eq. 34).
    ``double_track``: as ``quasi_static``, then bars and toe corrected on the handling layer's double-track
    model (ISO 4138 ramp steer) so that its measured roll and understeer gradients meet the targets.
    ``quasi_static``: the quasi-static double-track steady state (load transfer from the designed roll
    stiffness split, Magic Formula tyre load sensitivity; ``design.studies.quasi_static``); its linear-range
    gradient is linear in the toe gain, so p1 follows in closed form from one evaluation at p1 = 0. This is
    the seed's k_s "determined" per configuration instead of once (default; see docs/concepts.md).
    """

    SINGLE_TRACK = "single_track"
    QUASI_STATIC = "quasi_static"
    DOUBLE_TRACK = "double_track"


# double_track: after the closed-form design (toe from the quasi-static model), the anti-roll bars (total,
# split kept) and the front toe gain are corrected on the handling layer's double-track ISO 4138 ramp steer
# until its measured roll and understeer gradients meet the targets (each is close to linear in its
# parameter: roll stiffness from the measured gradient via eq. 24, toe by a secant on ku).
CALIBRATION_MAX_RUNS = 5
CALIBRATION_TOLERANCE = 0.01  # relative, on both gradients


class DesignTargets(Frozen):
    """Design targets and constants of seed 000 (Table 1, Table 2 and the text); all overridable."""

    body_frequency_hz: PositiveFloat = Field(1.4, description="Table 1: total body eigenfrequency")
    frequency_ratio_rear_front: PositiveFloat = Field(1.15, description="Table 1 / eq. 5: f_r / f_f")
    damping_ratio: PositiveFloat = Field(0.3, lt=1.5, description="Table 1: Lehr damping D of the body")
    damping_ratio_rear_front: PositiveFloat = Field(1.6, description="Table 1 / eq. 9: D_r / D_f")
    rebound_to_compression: PositiveFloat = Field(2.5, description="Table 1 / eq. 12 (Preda)")
    roll_gradient_deg_s2_per_m: PositiveFloat = Field(0.45, description="§3.5: roll angle per a_y, deg/(m/s^2)")
    roll_center_height_m: float = Field(0.09, ge=-0.1, le=0.3, description="§3.5: both axles, 90 mm")
    arb_ratio_balanced: PositiveFloat = Field(4.0, description="eq. 25: c_ARB,f/c_ARB,r at 50/50")
    arb_ratio_slope_front_heavy: float = Field(30.0, ge=0.0, description="eq. 25: slope for lam >= 0.5")
    arb_ratio_slope_rear_heavy: float = Field(50.0, ge=0.0, description="eq. 25: slope for lam < 0.5")
    arb_ratio_min: PositiveFloat = Field(1.0, description="eq. 25: ratio floor (lam >= 0.6)")
    camber_static_front_deg: float = Field(-0.5, description="Table 2 p0 front")
    camber_static_rear_deg: float = Field(-1.0, description="Table 2 p0 rear")
    camber_gain_front_deg_per_m: float = Field(-10.0, description="Table 2 p1 front at the reference track")
    camber_gain_rear_deg_per_m: float = Field(-16.0, description="Table 2 p1 rear at the reference track")
    reference_track_m: PositiveFloat = Field(1.7, description="§3.6: reference track of Table 2")
    reference_understeer_gradient_s2_per_m: float = Field(
        0.000325, ge=-0.01, le=0.01, description="§3.6: ku1, road-wheel angle (rad) per a_y (m/s^2)"
    )
    single_track_correction_ks: PositiveFloat = Field(0.94, description="§3.6 eq. 34: k_s")
    understeer_model: UndersteerModel = Field(UndersteerModel.QUASI_STATIC, description="model for p1 (toe)")

    @property
    def roll_gradient_rad_per_mps2(self) -> float:
        """Target roll gradient in rad per m/s^2."""
        return math.radians(self.roll_gradient_deg_s2_per_m)


@dataclass(frozen=True)
class DesignedValue:
    """One designed parameter with the target it meets (``achieved`` evaluated on the design model)."""

    path: str
    value: float
    unit: str
    target: str
    target_value: float
    achieved: float
    met: bool
    equation: str


@dataclass(frozen=True)
class DesignReport:
    """What was designed, from which targets, and whether each target is met."""

    vehicle_id: str
    targets: DesignTargets
    values: tuple[DesignedValue, ...]
    intermediate: dict[str, float] = field(default_factory=dict)
    messages: tuple[str, ...] = ()

    @property
    def all_met(self) -> bool:
        """True when every target is reached."""
        return all(v.met for v in self.values)

    @property
    def status(self) -> str:
        """'ok' when all targets are met, else 'targets not met'."""
        return "ok" if self.all_met else "targets not met"

    @property
    def metrics(self) -> dict[str, float]:
        """Intermediate design quantities (floats)."""
        return {k: float(v) for k, v in self.intermediate.items() if math.isfinite(v)}

    def to_dataframe(self):
        """One row per designed value."""
        import pandas as pd

        return pd.DataFrame([v.__dict__ for v in self.values])

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "vehicle": self.vehicle_id,
            "status": self.status,
            "values": [v.__dict__ for v in self.values],
            "intermediate": self.metrics,
            "messages": list(self.messages),
            "targets": self.targets.model_dump(),
        }


# ------------------------------------------------------------------------------------------ building blocks
def axle_frequencies_hz(total_hz: float, sprung_front_frac: float, ratio_rear_front: float) -> tuple[float, float]:
    """(f_f, f_r) from the total body frequency, sprung load factor and f_r/f_f (seed 000 eqs. 4-5), Hz."""
    # eq. 4: w^2 = lam w_f^2 + (1 - lam) w_r^2; eq. 5: w_r = i w_f
    f_f = total_hz / math.sqrt(sprung_front_frac + (1.0 - sprung_front_frac) * ratio_rear_front**2)
    return f_f, ratio_rear_front * f_f


def total_frequency_hz(f_front_hz: float, f_rear_hz: float, sprung_front_frac: float) -> float:
    """Total body frequency from the axle frequencies (seed 000 eq. 4), Hz."""
    return math.sqrt(sprung_front_frac * f_front_hz**2 + (1.0 - sprung_front_frac) * f_rear_hz**2)


def wheel_rate_for_body_mode(
    sprung_corner_kg: float, unsprung_kg: float, tire_rate_n_per_m: float, frequency_hz: float
) -> float:
    """Wheel rate k placing the undamped quarter car's body mode at ``frequency_hz``, N/m.

    det([k - m_s w^2, -k], [-k, k + k_t - m_u w^2]) = 0 is linear in k:
    k = m_s w^2 (k_t - m_u w^2) / (k_t - (m_s + m_u) w^2).
    """
    w2 = (2.0 * math.pi * frequency_hz) ** 2
    den = tire_rate_n_per_m - (sprung_corner_kg + unsprung_kg) * w2
    if den <= 0 or tire_rate_n_per_m <= unsprung_kg * w2:
        raise InputError(
            f"body frequency {frequency_hz:.2f} Hz not reachable with a tyre rate of {tire_rate_n_per_m:.0f} N/m",
            field="targets.body_frequency_hz",
        )
    return sprung_corner_kg * w2 * (tire_rate_n_per_m - unsprung_kg * w2) / den


def quarter_car_body_frequency_hz(
    sprung_corner_kg: float, unsprung_kg: float, wheel_rate_n_per_m: float, tire_rate_n_per_m: float
) -> float:
    """Undamped quarter-car body mode, Hz (closed form; used as the design check)."""
    ms, mu, k, kt = sprung_corner_kg, unsprung_kg, wheel_rate_n_per_m, tire_rate_n_per_m
    bq = ms * (k + kt) + mu * k
    disc = math.sqrt(bq * bq - 4 * ms * mu * k * kt)
    return math.sqrt((bq - disc) / (2 * ms * mu)) / (2.0 * math.pi)


def arb_ratio(front_load_frac: float, t: DesignTargets) -> float:
    """Front/rear anti-roll bar stiffness ratio from the static front load fraction (seed 000 eq. 25)."""
    d = front_load_frac - 0.5
    slope = t.arb_ratio_slope_front_heavy if d >= 0 else t.arb_ratio_slope_rear_heavy
    return max(t.arb_ratio_min, t.arb_ratio_balanced - slope * d)


@dataclass(frozen=True)
class _Geometry:
    mass_kg: float
    sprung_kg: float
    sprung_front_kg: float
    sprung_rear_kg: float
    front_frac: float
    sprung_cg_height_m: float
    track: dict
    unsprung: dict
    tire_rate: dict


def _geometry(vehicle: Vehicle) -> _Geometry:
    m = vehicle.mass.test_mass_kg
    lam = vehicle.mass.front_axle_load_frac
    ch = vehicle.chassis
    mu = {"front": ch.front.unsprung_mass_kg, "rear": ch.rear.unsprung_mass_kg}
    m_sf = m * lam - 2 * mu["front"]
    m_sr = m * (1 - lam) - 2 * mu["rear"]
    if m_sf <= 0 or m_sr <= 0:
        raise InputError("unsprung masses exceed an axle load", source=vehicle.id, field="chassis.*.unsprung_mass_kg")
    m_s = m_sf + m_sr
    r = {"front": vehicle.tires.front.dynamic_radius_m, "rear": vehicle.tires.rear.dynamic_radius_m}
    # sprung CG height: vehicle CG with the unsprung masses at the wheel centres (as models/double_track.py)
    h_s = (m * vehicle.mass.cg_height_m - 2 * (mu["front"] * r["front"] + mu["rear"] * r["rear"])) / m_s
    return _Geometry(
        m, m_s, m_sf, m_sr, lam, h_s,
        {"front": vehicle.dimensions.track_front_m, "rear": vehicle.dimensions.track_rear_m}, mu,
        {"front": ch.front.tire_vertical_stiffness_n_per_m, "rear": ch.rear.tire_vertical_stiffness_n_per_m},
    )  # fmt: skip


def single_track_understeer_gradient(vehicle: Vehicle, ks: float, tires=None) -> float:
    """ku2 of seed 000 eq. 34: m/l (l_r/(k_s C_f) - l_f/C_r), rad per m/s^2 (axle C at the static loads)."""
    from ..models.single_track import linear_single_track

    lst = linear_single_track(vehicle, tires)
    return (
        lst.mass_kg
        / lst.wheelbase_m
        * (lst.b_m / (ks * lst.cornering_stiffness_front_n_per_rad) - lst.a_m / lst.cornering_stiffness_rear_n_per_rad)
    )


QUASI_STATIC_ACCELS = tuple(0.5 + 0.25 * i for i in range(15))  # 0.5..4 m/s^2: the linear range


def design_understeer_gradient(vehicle: Vehicle, targets: DesignTargets | None = None, tires=None) -> float:
    """Understeer gradient of ``vehicle`` on the design model of ``targets.understeer_model``, rad s^2/m:
    ku2 (eq. 34) minus the front roll steer, or the quasi-static double-track linear-range slope."""
    t = targets or DesignTargets()
    if t.understeer_model == UndersteerModel.QUASI_STATIC:
        from .studies.quasi_static import steady_state_cornering

        return steady_state_cornering(vehicle, QUASI_STATIC_ACCELS, tires=tires).understeer_gradient_rad_per_mps2
    ku2 = single_track_understeer_gradient(vehicle, t.single_track_correction_ks, tires)
    return ku2 - vehicle.chassis.front.toe_per_travel_rad_per_m * front_roll_travel_per_accel(vehicle)


# ------------------------------------------------------------------------------------------------ design
def design_chassis(
    vehicle: Vehicle, targets: DesignTargets | None = None, *, tires=None
) -> tuple[Vehicle, DesignReport]:
    """Design springs, dampers, roll centres, anti-roll bars and camber/toe kinematics (seed 000 §3.4-3.6).

    Returns the vehicle with the designed ``chassis`` (each value noted as designed in ``estimated``) and a
    :class:`DesignReport` listing every value with the target it meets. ``tires`` = (front, rear) tyre
    objects for the cornering stiffness of eq. 34 (default: the vehicle's scaled default tyres).
    """
    t = targets or DesignTargets()
    g = _geometry(vehicle)
    lam_s = g.sprung_front_kg / g.sprung_kg
    ch = {}
    vals: list[DesignedValue] = []
    msgs: list[str] = []
    inter: dict[str, float] = {"sprung_mass_kg": g.sprung_kg, "sprung_front_frac": lam_s,
                               "sprung_cg_height_m": g.sprung_cg_height_m}  # fmt: skip

    # --- springs, seed 000 eqs. 1-7
    f_ax = dict(zip(("front", "rear"), axle_frequencies_hz(t.body_frequency_hz, lam_s, t.frequency_ratio_rear_front),
                    strict=True))  # fmt: skip
    corner = {"front": g.sprung_front_kg / 2, "rear": g.sprung_rear_kg / 2}
    ride = {}
    for ax in ("front", "rear"):
        kw = wheel_rate_for_body_mode(corner[ax], g.unsprung[ax], g.tire_rate[ax], f_ax[ax])
        ch[f"{ax}.spring_rate_n_per_m"] = kw
        ride[ax] = susp.ride_rate(kw, g.tire_rate[ax])
        got = quarter_car_body_frequency_hz(corner[ax], g.unsprung[ax], kw, g.tire_rate[ax])
        inter[f"body_frequency_{ax}_hz"] = got
        vals.append(DesignedValue(f"chassis.{ax}.spring_rate_n_per_m", kw, "N/m", f"body frequency {ax}, Hz",
                                  f_ax[ax], got, abs(got / f_ax[ax] - 1) < 1e-6, "eqs. 1-7"))  # fmt: skip
    f_tot = total_frequency_hz(inter["body_frequency_front_hz"], inter["body_frequency_rear_hz"], lam_s)
    inter["body_frequency_total_hz"] = f_tot

    # --- dampers, seed 000 eqs. 8-15 (per wheel, ride rates and sprung corner masses)
    c_total = 2 * (ride["front"] + ride["rear"])
    root = {ax: math.sqrt(2 * ride[ax] * 2 * corner[ax]) for ax in ("front", "rear")}
    d_front = t.damping_ratio * math.sqrt(c_total * g.sprung_kg) / (root["front"] + t.damping_ratio_rear_front *
                                                                   root["rear"])  # fmt: skip
    zeta = {"front": d_front, "rear": t.damping_ratio_rear_front * d_front}
    k = t.rebound_to_compression
    d_axle = {}
    for ax in ("front", "rear"):
        d_mean = 2.0 * zeta[ax] * math.sqrt(ride[ax] * corner[ax])  # per wheel, eqs. 10-11
        d_axle[ax] = 2 * d_mean
        ch[f"{ax}.damper_bump_ns_per_m"] = 2 * d_mean / (1 + k)  # eq. 14
        ch[f"{ax}.damper_rebound_ns_per_m"] = 2 * d_mean * k / (1 + k)  # eq. 15
        inter[f"damping_ratio_{ax}"] = zeta[ax]
        vals.append(DesignedValue(f"chassis.{ax}.damper_bump_ns_per_m", ch[f"{ax}.damper_bump_ns_per_m"], "N s/m",
                                  f"damping ratio {ax}", zeta[ax],
                                  zeta[ax], True, "eqs. 8-14"))  # fmt: skip
        vals.append(DesignedValue(f"chassis.{ax}.damper_rebound_ns_per_m", ch[f"{ax}.damper_rebound_ns_per_m"],
                                  "N s/m", "rebound/compression", k,
                                  ch[f"{ax}.damper_rebound_ns_per_m"] / ch[f"{ax}.damper_bump_ns_per_m"], True,
                                  "eqs. 12-15"))  # fmt: skip
    zeta_total = (d_axle["front"] + d_axle["rear"]) / (2 * math.sqrt(c_total * g.sprung_kg))  # eq. 8
    inter["damping_ratio_total"] = zeta_total

    # --- roll centres (§3.5) and anti-roll bars (eqs. 16-27)
    h_rc = t.roll_center_height_m
    for ax in ("front", "rear"):
        ch[f"{ax}.roll_center_height_m"] = h_rc
        vals.append(DesignedValue(f"chassis.{ax}.roll_center_height_m", h_rc, "m", "roll centre height, m",
                                  h_rc, h_rc, True, "§3.5"))  # fmt: skip
    arm = g.sprung_cg_height_m - h_rc
    if arm <= 0.05:
        raise InputError(f"sprung CG {g.sprung_cg_height_m:.3f} m is not above the roll centres {h_rc:.3f} m",
                         source=vehicle.id, field="mass.cg_height_m")  # fmt: skip
    grad = t.roll_gradient_rad_per_mps2
    c_req = susp.total_roll_stiffness_for_gradient(g.sprung_kg, arm, grad)  # eq. 24
    c_spr = {ax: susp.spring_roll_stiffness(ch[f"{ax}.spring_rate_n_per_m"], g.track[ax]) for ax in ("front", "rear")}
    c_tyre = {ax: 0.5 * g.tire_rate[ax] * g.track[ax] ** 2 * arm / g.sprung_cg_height_m for ax in ("front", "rear")}
    ratio = arb_ratio(g.front_frac, t)  # eq. 25

    def total(c_arb_front: float) -> float:  # eqs. 19-21 with c_ARB,r = c_ARB,f / ratio (eq. 27)
        return series(c_spr["front"] + c_arb_front, c_tyre["front"]) + series(
            c_spr["rear"] + c_arb_front / ratio, c_tyre["rear"]
        )

    if total(0.0) >= c_req:
        c_arb_f = 0.0
        msgs.append("springs alone are stiffer in roll than the roll-gradient target: no anti-roll bars")
    elif c_tyre["front"] + c_tyre["rear"] <= c_req:
        c_arb_f = 50.0 * c_req
        msgs.append("tyre roll compliance alone exceeds the roll-gradient target: bars at their limit")
    else:
        hi = c_req
        while total(hi) < c_req:
            hi *= 2.0
        c_arb_f = brentq(lambda x: total(x) - c_req, 0.0, hi, xtol=1e-6, rtol=1e-12)
    ch["front.anti_roll_bar_nm_per_rad"] = c_arb_f
    ch["rear.anti_roll_bar_nm_per_rad"] = c_arb_f / ratio
    c_got = total(c_arb_f)
    grad_got = susp.roll_gradient(g.sprung_kg, arm, c_got)
    met_roll = abs(grad_got / grad - 1) < 1e-6
    inter |= {"roll_stiffness_required_nm_per_rad": c_req, "roll_stiffness_nm_per_rad": c_got,
              "arb_ratio_front_rear": ratio, "roll_gradient_deg_per_g": math.degrees(grad_got) * G_MPS2}  # fmt: skip
    for ax in ("front", "rear"):
        vals.append(DesignedValue(f"chassis.{ax}.anti_roll_bar_nm_per_rad", ch[f"{ax}.anti_roll_bar_nm_per_rad"],
                                  "N m/rad", "roll gradient, deg s^2/m",
                                  t.roll_gradient_deg_s2_per_m, math.degrees(grad_got), met_roll,
                                  "eqs. 16-27"))  # fmt: skip

    # --- camber kinematics, Table 2 scaled to the track
    for ax in ("front", "rear"):
        gain_deg = getattr(t, f"camber_gain_{ax}_deg_per_m") * t.reference_track_m / g.track[ax]
        ch[f"{ax}.camber_per_travel_rad_per_m"] = math.radians(gain_deg)
        per_roll = gain_deg * g.track[ax] / 2  # camber change per unit body roll (deg/rad): track-independent
        ref = getattr(t, f"camber_gain_{ax}_deg_per_m") * t.reference_track_m / 2
        vals.append(DesignedValue(f"chassis.{ax}.camber_per_travel_rad_per_m", math.radians(gain_deg), "rad/m",
                                  "camber per roll (Table 2 at 1.7 m), deg/rad", ref, per_roll,
                                  abs(per_roll - ref) < 1e-9, "§3.6 Table 2"))  # fmt: skip
    inter["camber_static_front_deg"] = t.camber_static_front_deg
    inter["camber_static_rear_deg"] = t.camber_static_rear_deg

    # --- toe kinematics, eqs. 29-34 (front roll steer; rear toe kinematics zero)
    changes = {f"chassis.{k}": v for k, v in ch.items()}
    changes["chassis.front.toe_per_travel_rad_per_m"] = 0.0
    changes["chassis.rear.toe_per_travel_rad_per_m"] = 0.0
    trial = vehicle.with_changes(changes)
    ku1 = t.reference_understeer_gradient_s2_per_m
    ku2 = single_track_understeer_gradient(trial, t.single_track_correction_ks, tires)  # eq. 34
    s_f = front_roll_travel_per_accel(trial)  # eqs. 30-31
    inter |= {"understeer_gradient_single_track_s2_per_m": ku2, "front_travel_per_accel_m_s2_per_m": s_f}
    if t.understeer_model in (UndersteerModel.QUASI_STATIC, UndersteerModel.DOUBLE_TRACK):
        from .studies.quasi_static import steady_state_cornering

        ku0 = steady_state_cornering(trial, QUASI_STATIC_ACCELS, tires=tires).understeer_gradient_rad_per_mps2
        inter["understeer_gradient_quasi_static_no_toe_s2_per_m"] = ku0
    else:
        ku0 = ku2
    p1 = (ku0 - ku1) / s_f  # eqs. 32-33
    changes["chassis.front.toe_per_travel_rad_per_m"] = p1
    designed = vehicle.with_changes(changes)
    notes = dict(designed.estimated)
    for path in changes:
        notes[path] = DESIGNED_NOTE.format(target=path.split(".")[-1])
    designed = designed.model_copy(update={"estimated": notes})
    if t.understeer_model == UndersteerModel.DOUBLE_TRACK:
        designed, cal = calibrate_on_double_track(designed, t, ratio, s_f, tires=tires)
        inter |= cal["intermediate"]
        msgs.extend(cal["messages"])
        p1 = designed.chassis.front.toe_per_travel_rad_per_m
        ku_got = cal["understeer_gradient_rad_per_mps2"]
        grad_got = cal["roll_gradient_rad_per_mps2"]
        met_roll = abs(grad_got / grad - 1) <= 0.03
        vals = [
            DesignedValue(v.path, getattr(designed.chassis.front if ".front." in v.path else designed.chassis.rear,
                                          v.path.split(".")[-1]), v.unit, v.target + " (double track)",
                          v.target_value, math.degrees(grad_got), met_roll, v.equation)
            if v.path.endswith("anti_roll_bar_nm_per_rad") else v
            for v in vals
        ]  # fmt: skip
        inter["roll_gradient_deg_per_g"] = math.degrees(grad_got) * G_MPS2
    else:
        ku_got = design_understeer_gradient(designed, t, tires)
    inter["understeer_gradient_s2_per_m"] = ku_got
    inter["understeer_gradient_deg_per_g"] = math.degrees(ku_got) * G_MPS2
    vals.append(DesignedValue("chassis.front.toe_per_travel_rad_per_m", p1, "rad/m",
                              f"ku1 ({t.understeer_model.value}), s^2/m",
                              ku1, ku_got, abs(ku_got - ku1) <= 0.03 * abs(ku1) + 1e-7, "eqs. 29-34"))  # fmt: skip
    vals.append(DesignedValue("chassis.rear.toe_per_travel_rad_per_m", 0.0, "rad/m", "no rear roll steer",
                              0.0, 0.0, True, "§3.6"))  # fmt: skip
    if abs(p1) > LARGE_ROLL_STEER_RAD_PER_M:
        msgs.append(
            f"large front roll steer {p1:+.3f} rad/m needed for ku1 (beyond {LARGE_ROLL_STEER_RAD_PER_M} rad/m)"
        )
    if not met_roll:
        msgs.append(f"roll gradient {math.degrees(grad_got):.3f} deg/(m/s^2) instead of "
                    f"{t.roll_gradient_deg_s2_per_m:.3f}")  # fmt: skip
    return designed, DesignReport(vehicle.id, t, tuple(vals), inter, tuple(msgs))


def calibrate_on_double_track(
    vehicle: Vehicle, targets: DesignTargets, arb_ratio_front_rear: float, travel_per_accel: float, *, tires=None
) -> tuple[Vehicle, dict]:
    """Correct the bars and the front toe gain on the handling double-track model (ISO 4138 ramp steer).

    Returns the corrected vehicle and a dict with the measured gradients (rad per m/s^2), messages and
    intermediate figures. If the handling layer is not available, the vehicle is returned unchanged with
    the quasi-static figures and a message.
    """
    try:
        from ..maneuvers.handling import RampSteer
    except ImportError:  # pragma: no cover - handling layer missing
        from .studies.quasi_static import steady_state_cornering

        c = steady_state_cornering(vehicle, QUASI_STATIC_ACCELS, tires=tires)
        return vehicle, {"understeer_gradient_rad_per_mps2": c.understeer_gradient_rad_per_mps2,
                         "roll_gradient_rad_per_mps2": c.roll_gradient_rad_per_mps2, "intermediate": {},
                         "messages": ["handling layer not available: quasi-static toe kept"]}  # fmt: skip
    g = _geometry(vehicle)
    arm = g.sprung_cg_height_m - vehicle.chassis.front.roll_center_height_m
    ku1 = targets.reference_understeer_gradient_s2_per_m
    grad_t = targets.roll_gradient_rad_per_mps2
    msgs: list[str] = []
    v = vehicle
    slope = -travel_per_accel  # d ku / d p1 of the design model
    last = None
    ku_m = grad_m = math.nan
    runs = 0
    for runs in range(1, CALIBRATION_MAX_RUNS + 1):  # noqa: B007
        res = RampSteer().run(v if tires is None else _setup_with(v, tires))
        if not res.ok or "understeer_gradient_deg_per_g" not in res.metrics:
            msgs.append(f"double-track ramp steer failed ({res.status}): calibration stopped")
            break
        ku_m = math.radians(res.metrics["understeer_gradient_deg_per_g"]) / G_MPS2
        grad_m = math.radians(res.metrics["roll_gradient_deg_per_g"]) / G_MPS2
        p1 = v.chassis.front.toe_per_travel_rad_per_m
        if last is not None and abs(p1 - last[0]) > 1e-9:
            slope = (ku_m - last[1]) / (p1 - last[0])
        ok_ku = abs(ku_m - ku1) <= CALIBRATION_TOLERANCE * abs(ku1) + 1e-8
        ok_roll = abs(grad_m / grad_t - 1) <= CALIBRATION_TOLERANCE
        arb_f, arb_r = v.chassis.front.anti_roll_bar_nm_per_rad, v.chassis.rear.anti_roll_bar_nm_per_rad
        # eq. 24 on the measured gradient: the stiffness change that moves it to the target
        delta = g.sprung_kg * arm * (1.0 / grad_t - 1.0 / grad_m)
        total = max(arb_f + arb_r + delta, 0.0)
        if ok_ku and (ok_roll or (total == 0.0 and arb_f + arb_r == 0.0)):
            break
        if runs == CALIBRATION_MAX_RUNS:
            break
        last = (p1, ku_m)
        changes = {"chassis.front.toe_per_travel_rad_per_m": p1 - (ku_m - ku1) / slope}
        if not ok_roll:
            changes["chassis.front.anti_roll_bar_nm_per_rad"] = (
                total * arb_ratio_front_rear / (1 + arb_ratio_front_rear)
            )
            changes["chassis.rear.anti_roll_bar_nm_per_rad"] = total / (1 + arb_ratio_front_rear)
        v = v.with_changes(changes, note=DESIGNED_NOTE.format(target="double-track calibration"))
    if abs(grad_m / grad_t - 1) > 0.03:
        msgs.append(f"double track: roll gradient {math.degrees(grad_m):.3f} deg/(m/s^2) with bars at "
                    f"{v.chassis.front.anti_roll_bar_nm_per_rad:.0f}/{v.chassis.rear.anti_roll_bar_nm_per_rad:.0f} "
                    f"N m/rad (target {targets.roll_gradient_deg_s2_per_m})")  # fmt: skip
    return v, {
        "understeer_gradient_rad_per_mps2": ku_m,
        "roll_gradient_rad_per_mps2": grad_m,
        "intermediate": {"double_track_runs": float(runs)},
        "messages": msgs,
    }


def _setup_with(vehicle: Vehicle, tires):
    from ..maneuvers.handling import setup_for

    return setup_for(vehicle, tires)


def design_concept(
    vehicle: Vehicle,
    targets: DesignTargets | None = None,
    *,
    target_front_frac: float | None = 0.5,
    tires=None,
) -> tuple[Vehicle, DesignReport]:
    """Mass roll-up, battery positioned for ``target_front_frac`` (None: keep), CG/inertias, then the chassis.

    The whole seed 000 §3.3-3.6 chain; the report's ``intermediate`` adds the roll-up figures.
    """
    from .mass.rollup import apply_rollup, mass_rollup, position_battery

    r = mass_rollup(vehicle)
    if target_front_frac is not None:
        r = position_battery(r, target_front_frac)
    v = apply_rollup(vehicle, r)
    designed, rep = design_chassis(v, targets, tires=tires)
    inter = dict(rep.intermediate)
    inter |= {f"rollup_{k}": val for k, val in r.metrics.items()}
    msgs = rep.messages
    if not r.inertia_valid:
        msgs = (*msgs, f"yaw dynamic index {r.dynamic_index:.2f} outside the published range 0.8-1.2")
    return designed, DesignReport(rep.vehicle_id, rep.targets, rep.values, inter, msgs)
