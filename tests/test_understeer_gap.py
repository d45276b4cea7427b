"""The double track and the design model on the linear understeer gradient (docs/handling.md, "Where the rest
comes from"): compared like with like, the ISO 4138 constant-speed test with discrete held steering-wheel angles
(no ramp transient) against the design model at the same 100 km/h with its second-order terms (pitch from the
sideslip's forward acceleration, the steered wheels' forces turned by the steer angle, the drive force's
combined slip) agree within 5 % (0.6 % on the fleet); the 20 s ramp's transient and the circle's missing terms
make the old gap."""

from __future__ import annotations

import math

import numpy as np
import pytest

import evbench
from evbench.core.errors import InputError
from evbench.core.units import G_MPS2
from evbench.maneuvers.handling import RampSteer, setup_for
from evbench.maneuvers.handling.steady_state_discrete import NOT_SETTLED
from evbench.models import quasi_static as qs
from evbench.models import quasi_static_speed as qss
from evbench.models.body import MassGeometry

AY_MPS2 = np.arange(0.5, 4.0 + 1e-9, 0.25)  # the linear range of both models
DEG_PER_G = math.degrees(1.0) * G_MPS2


def _gradients(vehicle_id: str) -> dict[str, float]:
    v = evbench.load_vehicle(vehicle_id)
    s = setup_for(v)
    discrete = RampSteer(method="discrete").run(s)
    assert discrete.ok and not [n for n in discrete.notes if n.startswith(NOT_SETTLED)]
    assert discrete.metrics["held_points"] == AY_MPS2.size
    circle = qs.steady_state_cornering(v, AY_MPS2).understeer_gradient_rad_per_mps2
    test = qs.steady_state_cornering(v, AY_MPS2, speed_kmh=qss.ISO_4138_SPEED_KMH).understeer_gradient_rad_per_mps2
    return {
        "ramp": RampSteer().run(s).metrics["understeer_gradient_deg_per_g"],
        "discrete": discrete.metrics["understeer_gradient_deg_per_g"],
        "circle": circle * DEG_PER_G,
        "test": test * DEG_PER_G,
    }


@pytest.mark.parametrize(
    ("vehicle_id", "ramp_minus_discrete", "discrete_minus_test"),
    [("tesla_m3_srp_2021", 0.0106, -0.0006), ("peugeot_e208_2020", 0.0020, -0.0009)],
)
def test_discrete_steer_and_design_model_at_the_test_speed_agree(vehicle_id, ramp_minus_discrete, discrete_minus_test):
    """Model 3 (RWD, the largest relative gap before: ramp 24 % above the circle) and e-208 (FWD)."""
    g = _gradients(vehicle_id)
    assert g["ramp"] - g["discrete"] == pytest.approx(ramp_minus_discrete, abs=0.001)  # the ramp's transient
    assert g["discrete"] - g["test"] == pytest.approx(discrete_minus_test, abs=0.001)
    assert abs(g["discrete"] / g["test"] - 1.0) < 0.05  # the consistency target
    assert g["test"] - g["circle"] > 0.013  # the circle leaves the second-order terms out


def test_the_slower_ramp_approaches_the_discrete_steer():
    """The ramp's transient falls as 1 / duration (Model 3: 20 s +0.0106, 80 s +0.0026 deg/g)."""
    s = setup_for(evbench.load_vehicle("tesla_m3_srp_2021"))
    slow = RampSteer(ramp_duration_s=80.0).run(s).metrics["understeer_gradient_deg_per_g"]
    held = RampSteer(method="discrete").run(s).metrics["understeer_gradient_deg_per_g"]
    assert slow - held == pytest.approx(0.0026, abs=0.001)


def test_pitch_transfer_is_m_h_ax_over_l():
    """Closed form of the sideslip pitch term: the front axle loses m h a_x / L."""
    v = evbench.load_vehicle("audi_etron55_2019")
    g = MassGeometry.from_vehicle(v)
    ax = np.array([0.0, 0.05, -0.2])
    expected = g.mass_kg * g.cg_height_m * ax / g.wheelbase_m
    assert qss.pitch_transfer_n(g.mass_kg, g.cg_height_m, g.wheelbase_m, ax) == pytest.approx(expected, rel=1e-12)
    st = qs.solve_steady_state(v, qs.symmetric_tyres(v), AY_MPS2, (*qs.TERMS, "sideslip_pitch"), speed_mps=27.0)
    base = qs.solve_steady_state(v, qs.symmetric_tyres(v), AY_MPS2, qs.TERMS, speed_mps=27.0)
    front_loss = sum(base["fz"]["front"]) - sum(st["fz"]["front"])
    assert front_loss == pytest.approx(g.mass_kg * g.cg_height_m * st["ax"] / g.wheelbase_m, rel=1e-9)
    assert st["ax"][-1] == pytest.approx(-AY_MPS2[-1] * math.tan(st["sideslip"][-1]), rel=1e-12)  # a_x = -r v_y


def test_steered_wheel_forces_vanish_at_zero_steer_and_oppose_the_turn():
    """The rotation term: no yaw moment and no change of the front tyres' force at delta = 0; against the
    turn (negative in a left turn) with the outer wheel's larger side force."""
    v = evbench.load_vehicle("peugeot_e208_2020")
    g = MassGeometry.from_vehicle(v)
    ay = np.array([2.0, 4.0])
    cs = qss.ConstantSpeed(v, g, 27.0, ay, (*qs.TERMS, "steered_wheel_forces"))
    fz = {ax: (np.full(2, 3000.0), np.full(2, 5000.0)) for ax in ("front", "rear")}
    zero = {"front": np.zeros(2), "rear": np.zeros(2)}
    a_r = np.array([0.01, 0.02])
    u = np.tan(-a_r) + cs.c * g.b_m
    straight = {"front": -np.arctan(u + cs.c * g.a_m), "rear": a_r}  # front slip that makes delta = 0
    tyres = qs.symmetric_tyres(v)
    cs.update(tyres, fz, straight, zero, {"front": np.zeros(2), "rear": np.zeros(2)})
    assert cs.delta == pytest.approx(0.0, abs=1e-15)
    assert cs.yaw_moment_nm == pytest.approx(0.0, abs=1e-9)
    assert cs.front_tyre_force_n(np.array([1000.0, 2000.0])) == pytest.approx([1000.0, 2000.0], abs=1e-9)
    cs.update(
        tyres, fz, {"front": np.array([0.02, 0.04]), "rear": a_r}, zero, {"front": np.zeros(2), "rear": np.zeros(2)}
    )
    assert (cs.delta > 0).all() and (cs.yaw_moment_nm < 0).all()
    assert cs.share == pytest.approx(1.0)  # FWD: the whole drive force on the steered axle


def test_discrete_method_inputs():
    s = setup_for(evbench.load_vehicle("peugeot_e208_2020"))
    with pytest.raises(InputError, match="accepted: ramp, discrete"):
        RampSteer(method="held").run(s)
    with pytest.raises(InputError, match="hold_s"):
        RampSteer(method="discrete", hold_s=3.0).run(s)
    with pytest.raises(InputError, match="0.05-0.5"):
        RampSteer(method="discrete", step_lateral_accel_mps2=1.0).run(s)


def test_drive_slip_gives_the_wheel_force_and_follows_the_driven_axle():
    """Closed form of the combined-slip term: the slip ratio found gives the wheel's longitudinal force at its
    slip angle; the term is oversteer on a rear-driven car and understeer on a front-driven one."""
    v = evbench.load_vehicle("tesla_m3_srp_2021")
    tyre = qs.symmetric_tyres(v)["rear"]
    fz, fx, alpha = np.array([4000.0, 3000.0, 0.0]), np.array([300.0, -20.0, 100.0]), np.array([0.02, 0.03, 0.02])
    k = qss.slip_ratio_for(tyre, fz, fx, alpha, 0.0)
    assert np.asarray(tyre.forces(fz[:2], k[:2], -alpha[:2], 0.0).fx_n) == pytest.approx(fx[:2], abs=1e-6)
    assert k[2] == 0.0  # an unloaded wheel
    terms = (*qs.TERMS, "sideslip_pitch", "steered_wheel_forces")
    for vehicle_id, sign in (("tesla_m3_srp_2021", -1.0), ("peugeot_e208_2020", 1.0)):
        car = evbench.load_vehicle(vehicle_id)
        t = qs.symmetric_tyres(car)
        grad = [
            np.polyfit(AY_MPS2, st["delta"] - st["kinematic"], 1)[0]
            for st in (
                qs.solve_steady_state(car, t, AY_MPS2, x, speed_mps=27.78) for x in (terms, (*terms, "drive_slip"))
            )
        ]
        assert sign * (grad[1] - grad[0]) * DEG_PER_G > 0.002


def test_budget_at_the_test_speed_adds_up():
    """The budget's terms at 100 km/h, the three second-order rows included, sum to the design model's
    gradient at that speed."""
    from evbench.design.chassis.understeer_budget import TEST_TERMS, understeer_budget

    v = evbench.load_vehicle("audi_etron55_2019")
    b = understeer_budget(v, speed_kmh=qss.ISO_4138_SPEED_KMH)
    model = qs.steady_state_cornering(v, AY_MPS2, speed_kmh=qss.ISO_4138_SPEED_KMH)
    assert sum(b[t] for t in TEST_TERMS) == pytest.approx(model.understeer_gradient_rad_per_mps2, rel=1e-9)
    assert b["sideslip_pitch"] * DEG_PER_G == pytest.approx(0.0111, abs=0.0005)


def test_double_track_pitch_transfer_is_the_closed_form_plus_its_gravity_term():
    """The double track's front axle loses m h a_x / L in a held turn (Model 3, 5.2 m/s^2: a_x = 0.10 m/s^2,
    31 N), 3.2 % more from its pitch's gravity term m_s g h_s theta, which the design model leaves out."""
    from evbench.maneuvers.handling.steady_state_discrete import held_point

    v = evbench.load_vehicle("tesla_m3_srp_2021")
    s, g = setup_for(v), MassGeometry.from_vehicle(v)
    loads = []
    for sw in (0.0, 0.021 * s.steering_ratio):
        ch = held_point(s, sw, 100.0 / 3.6, 15.0)[0].channels
        m = ch["time_s"] > 14.0
        loads.append(((ch["fz_fl_n"] + ch["fz_fr_n"])[m].mean(), ch["longitudinal_accel_mps2"][m].mean()))
    closed = qss.pitch_transfer_n(g.mass_kg, g.cg_height_m, g.wheelbase_m, loads[1][1])
    assert (loads[0][0] - loads[1][0]) / closed == pytest.approx(1.032, abs=0.005)
