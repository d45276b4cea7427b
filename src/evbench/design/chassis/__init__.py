"""Automatic chassis parameterisation of a concept (Angerer et al. 2019, §3.4-3.6).

``design_chassis(vehicle, targets) -> (Vehicle, DesignReport)`` designs springs, dampers, roll centres,
anti-roll bars and camber/toe kinematics from the vehicle's mass, load split, CG height, tracks, unsprung
masses and tyres, so that concepts with different powertrains are compared on equally well-designed chassis.
The design depends only on those inputs (never on the previous chassis), so it is idempotent.

The paper's equations are garbled in the text; each step is reconstructed from the physics and the
reconstruction is written next to the code (``# eq. N`` of Angerer et al. 2019). The steps are modules:
:mod:`.springs` (eqs. 1-7), :mod:`.dampers` (eqs. 8-15), :mod:`.anti_roll_bars` (eqs. 16-27),
:mod:`.kinematics` (Table 2 camber, eqs. 29-34 toe), :mod:`.calibration` (correction on the double-track
model), composed by :func:`.design.design_chassis`. Summary of the reconstruction:

* eqs. 1-7 (springs): total body frequency w^2 = (c_f + c_r)/m_s, axle frequencies w_i^2 = c_i/m_s,i,
  sprung load factor lam = m_s,f/m_s -> w^2 = lam w_f^2 + (1 - lam) w_r^2 (eq. 4); ratio w_r = i_w w_f (eq. 5)
  -> w_f = w / sqrt(lam + (1 - lam) i_w^2). The corner rate is solved so that the *undamped quarter car*
  (sprung corner mass, unsprung mass, tyre) has its body mode at w_i exactly (assumption: the paper's [28]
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
  paper's steeper slope for rear-heavy cars); lam is the static front axle load fraction. The mass term of
  eq. 26 is not recoverable from the text and is left out (the rule is mass-independent here).
* Table 2 camber: p1 scaled by t_ref/t (same camber change per roll angle at any track, t_ref = 1.7 m);
  static p0 reported (the chassis parameters have no static camber field).
* eqs. 29-34 (toe): required extra steer (ku1 - ku2) a_y (eq. 29) from front roll steer
  delta_kin = p1_toe s_f a_y (eq. 30), s_f = suspension travel per a_y from the roll (eq. 31: body roll
  grad a_y, of which the fraction c_f/c_S,f is suspension deflection; the paper uses the body roll) ->
  p1_toe = (ku2 - ku1)/s_f (eqs. 32-33); ku2 from the single-track model (eq. 34) with the front axle
  cornering stiffness multiplied by k_s = 0.94 (assumption on where k_s enters). Because a constant k_s
  does not hold across load splits on a model with load transfer, the default ``understeer_model`` is
  ``quasi_static``: ku2 is evaluated on the quasi-static double-track steady state instead (the paper's
  "k_s determined" per configuration); ``single_track`` reproduces the paper's analytic route.
"""

from __future__ import annotations

from ...core.lazy import lazy_attributes

_EXPORTS = {
    "DESIGNED_NOTE": "targets",
    "LARGE_ROLL_STEER_RAD_PER_M": "targets",
    "DesignedValue": "targets",
    "DesignReport": "targets",
    "DesignTargets": "targets",
    "UndersteerModel": "targets",
    "axle_frequencies_hz": "springs",
    "quarter_car_body_frequency_hz": "springs",
    "total_frequency_hz": "springs",
    "wheel_rate_for_body_mode": "springs",
    "design_springs": "springs",
    "design_dampers": "dampers",
    "arb_ratio": "anti_roll_bars",
    "design_anti_roll_bars": "anti_roll_bars",
    "design_roll_centres": "anti_roll_bars",
    "QUASI_STATIC_ACCELS": "kinematics",
    "design_camber": "kinematics",
    "design_understeer_gradient": "kinematics",
    "front_toe_gain": "kinematics",
    "single_track_understeer_gradient": "kinematics",
    "CALIBRATION_MAX_RUNS": "calibration",
    "CALIBRATION_TOLERANCE": "calibration",
    "calibrate_on_double_track": "calibration",
    "design_chassis": "design",
    "design_concept": "design",
}
__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_attributes(globals(), {name: f".{module}" for name, module in _EXPORTS.items()})
