"""Double-track model: solve_ivp cross-check, single-track limit at small a_y, energy, roll gradient."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import evbench
from evbench.components import suspension as susp
from evbench.components.tire import linear_tire, tires_for_vehicle
from evbench.models.double_track import (
    A,
    S,
    U,
    derivatives,
    double_track_params,
    initial_state,
    simulate_open_loop,
    total_energy_j,
)
from evbench.models.single_track import LinearSingleTrack


@pytest.fixture(scope="module")
def vehicle():
    return evbench.load_vehicle("tesla_m3_srp_2021")


def _no_kinematics(v):
    ch = v.chassis
    return v.with_changes({"chassis.front.camber_per_travel_rad_per_m": 0.0, "chassis.rear.camber_per_travel_rad_per_m": 0.0,
                           "chassis.front.toe_per_travel_rad_per_m": 0.0, "chassis.rear.toe_per_travel_rad_per_m": 0.0,
                           "chassis.front.roll_center_height_m": ch.front.roll_center_height_m})  # fmt: skip


def test_rk4_matches_solve_ivp(vehicle):
    p, args = double_track_params(vehicle)
    x0 = initial_state(p, 25.0)
    u = np.zeros(U.N)
    u[U.DELTA] = math.radians(1.5)
    u[U.TORQUE + 2] = u[U.TORQUE + 3] = 150.0
    n, dt = 800, 1e-3
    xs, _ = simulate_open_loop(x0, np.tile(u, (n, 1)), dt, p, *args)
    aux = np.zeros(A.N)
    sol = solve_ivp(lambda t, x: derivatives(x, u, p, *args, aux), (0.0, n * dt), x0, method="DOP853", rtol=1e-9,
                    atol=1e-9)  # fmt: skip
    ref = sol.y[:, -1]
    for idx in (S.VX, S.VY, S.R, S.ROLL, S.PITCH, S.Y, S.PSI):
        assert xs[-1, idx] == pytest.approx(ref[idx], rel=1e-4, abs=1e-6), idx


def test_small_ay_approaches_single_track(vehicle):
    v = _no_kinematics(vehicle)
    # aligning moments and camber thrust (from body roll) are not in the single-track model: switch them off
    no_camber = dict.fromkeys(("PVY3", "PVY4", "PHY3", "PKY3", "PDY3", "PEY3", "PEY4"), 0.0)
    tf, tr = (t.symmetric().with_coefficients(**no_camber) for t in tires_for_vehicle(v))
    p, args = double_track_params(v, (tf, tr), rolling_resistance=0.0, with_mz=False)
    p = p._replace(cda_m2=0.0)
    m = p.mass_kg
    fz = m * 9.80665 / (p.a_m + p.b_m) / 2
    lin = LinearSingleTrack(m, p.yaw_inertia_kgm2, p.a_m, p.b_m, 2 * tf.cornering_stiffness_n_per_rad(fz * p.b_m),
                            2 * tr.cornering_stiffness_n_per_rad(fz * p.a_m), v.chassis.steering_ratio)  # fmt: skip
    x0 = initial_state(p, 25.0)
    n = 6000
    u = np.zeros((n, U.N))
    u[:, U.DELTA] = math.radians(0.2)  # a_y ~ 1 m/s^2
    xs, aux = simulate_open_loop(x0, u, 1e-3, p, *args)
    gain = xs[-1, S.R] / math.radians(0.2)
    assert aux[-2, A.AY] < 1.5
    assert gain == pytest.approx(lin.yaw_rate_gain_per_s(xs[-1, S.VX]), rel=0.02)


def test_energy_conserved_in_free_rolling_coast(vehicle):
    lt = linear_tire(15.0)
    p, args = double_track_params(vehicle, (lt, lt), rolling_resistance=0.0)
    p = p._replace(cda_m2=0.0, damper_bump_f_ns_per_m=0.0, damper_bump_r_ns_per_m=0.0,
                   damper_rebound_f_ns_per_m=0.0, damper_rebound_r_ns_per_m=0.0)  # fmt: skip
    x0 = initial_state(p, 30.0)
    x0[S.Z] = 0.02  # body bounce and pitch without damping
    x0[S.PITCH] = 0.005
    xs, _ = simulate_open_loop(x0, np.zeros((3000, U.N)), 1e-3, p, *args)
    e0, e1 = total_energy_j(xs[0], p), total_energy_j(xs[-1], p)
    assert abs(xs[:, S.Z]).max() > 0.01  # it did oscillate
    assert e1 == pytest.approx(e0, rel=1e-7)
    # with dampers the energy must fall (the test can fail)
    p2, _ = double_track_params(vehicle, (lt, lt), rolling_resistance=0.0)
    xs2, _ = simulate_open_loop(x0, np.zeros((3000, U.N)), 1e-3, p2._replace(cda_m2=0.0), *args)
    assert total_energy_j(xs2[-1], p2) < e0 - 10.0


def test_roll_gradient_matches_closed_form(vehicle):
    v = _no_kinematics(vehicle)
    from evbench.maneuvers.handling import RampSteer, setup_for

    res = RampSteer(speed_kmh=80.0).run(setup_for(v))
    p, _ = double_track_params(v)
    L = p.a_m + p.b_m
    k = (0.5 * p.ride_rate_f_n_per_m * p.track_f_m**2 + p.arb_f_nm_per_rad
         + 0.5 * p.ride_rate_r_n_per_m * p.track_r_m**2 + p.arb_r_nm_per_rad)  # fmt: skip
    arm = p.sprung_cg_height_m - (p.roll_center_f_m + (p.roll_center_r_m - p.roll_center_f_m) * p.a_m / L)
    # a_y of the whole vehicle acts on the sprung mass: gradient per m/s^2
    closed = susp.roll_gradient(p.sprung_mass_kg, arm, k)
    assert res.metrics["roll_gradient_deg_per_g"] == pytest.approx(math.degrees(closed) * 9.80665, rel=0.05)
