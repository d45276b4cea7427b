"""IPM dq model (in-wheel motor study, eqs. 1-4) against closed forms and its limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbench.components.machine.ipm import (
    IpmParameters,
    base_speed_radps,
    ipm_from_rating,
    ipm_map,
    mtpa_angle_rad,
    operating_points,
    torque_envelope,
)
from evbench.core.errors import InputError

RPM = math.pi / 30.0


def surface_pm(r=0.0, v_dc=400.0):
    return IpmParameters(
        resistance_ohm=r, ld_h=2e-4, lq_h=2e-4, psi_pm_vs=0.08, pole_pairs=4, current_max_a=400.0, dc_voltage_v=v_dc
    )


def interior_pm(r=0.0, v_dc=400.0):
    return IpmParameters(
        resistance_ohm=r,
        ld_h=1.0e-4,
        lq_h=2.5e-4,
        psi_pm_vs=0.06,
        pole_pairs=4,
        current_max_a=500.0,
        dc_voltage_v=v_dc,
        iron_hyst_ws=2.0,
        iron_eddy_ws2=0.002,
        friction_nms=0.1,
        windage_nms3=1e-9,
    )


def test_mtpa_angle_zero_for_surface_machine():
    p = surface_pm()
    assert mtpa_angle_rad(p, 300.0) == 0.0
    op = operating_points(p, 10.0, [50.0, 150.0, 300.0])  # low speed: no field weakening
    np.testing.assert_allclose(op.id_a, 0.0, atol=1e-9)
    np.testing.assert_allclose(op.iq_a, np.array([50.0, 150.0, 300.0]) / (1.5 * 4 * 0.08), rtol=1e-9)


def test_mtpa_of_ipm_matches_closed_form():
    p = interior_pm()
    beta = mtpa_angle_rad(p, 500.0)
    assert 0.0 < beta < math.pi / 4
    i_d, i_q = -500.0 * math.sin(beta), 500.0 * math.cos(beta)
    t = 1.5 * 4 * (0.06 * i_q + (1.0e-4 - 2.5e-4) * i_d * i_q)
    # the numerical least-current point for that torque at low speed is the closed-form MTPA point
    op = operating_points(p, 1.0, t)
    assert float(op.id_a) == pytest.approx(i_d, rel=1e-4)
    assert float(op.iq_a) == pytest.approx(i_q, rel=1e-4)
    # and it is the largest torque at that current: neighbouring angles give less
    for db in (-0.05, 0.05):
        b = beta + db
        tb = 1.5 * 4 * (0.06 * 500 * math.cos(b) + (1.0e-4 - 2.5e-4) * (-500 * math.sin(b)) * 500 * math.cos(b))
        assert tb < t


@pytest.mark.parametrize("make", [surface_pm, interior_pm])
def test_base_speed_and_corner_from_voltage_limit(make):
    p = make()
    wb = base_speed_radps(p)
    # closed form for the surface machine: w_b = V_max / (p sqrt(psi^2 + (L I)^2))
    if p.ld_h == p.lq_h:
        v_max = 0.95 * 400 / math.sqrt(3)
        assert wb == pytest.approx(v_max / (4 * math.hypot(0.08, 2e-4 * 400)), rel=1e-12)
    tmax, _ = torque_envelope(p, np.array([0.0, 0.97 * wb, 1.05 * wb, 1.5 * wb]))
    assert tmax[0] == pytest.approx(tmax[1], rel=1e-6)
    assert tmax[2] < tmax[1] * 0.999
    assert tmax[3] < tmax[2]


@pytest.mark.parametrize("make", [surface_pm, interior_pm])
@pytest.mark.parametrize("r", [0.0, 0.01])
def test_envelope_obeys_current_circle_and_voltage_ellipse(make, r):
    p = make(r=r)
    w = np.linspace(0.0, 3.0 * base_speed_radps(p), 60)
    for sign, env in zip((1, -1), torque_envelope(p, w), strict=True):
        op = operating_points(p, w, env)
        assert op.feasible.all()
        assert np.all(np.hypot(op.id_a, op.iq_a) <= p.current_max_a * (1 + 1e-6))
        assert np.all(np.hypot(op.vd_v, op.vq_v) <= p.voltage_max_v * (1 + 1e-6))
        assert np.all(sign * env >= 0)
        # 2 % more torque is infeasible wherever the envelope is positive
        more = operating_points(p, w[np.abs(env) > 1], env[np.abs(env) > 1] * 1.02)
        assert not more.feasible.any()


def test_map_from_rating_delivers_rating():
    w_max = 16000 * RPM
    p = ipm_from_rating(420.0, 240e3, w_max, 360.0)
    m = ipm_map(p, w_max, 100, 100, power_limit_w=240e3)
    assert m.loss_w.shape == (100, 100)
    assert m.max_torque_nm[0] == pytest.approx(420.0, rel=1e-3)
    corner = 240e3 / 420.0
    tq, _ = m.envelope(0.9 * corner)
    assert float(tq) == pytest.approx(420.0, rel=1e-3)
    assert m.max_torque_nm[-1] * w_max == pytest.approx(240e3, rel=1e-3)
    assert 0.94 < m.peak_efficiency() < 0.985
    assert np.all(np.isfinite(m.loss_w)) and np.all(m.loss_w >= 0)


def test_lower_dc_voltage_lowers_corner_speed():
    w_max = 16000 * RPM
    p = ipm_from_rating(420.0, 240e3, w_max, 360.0)
    wb_hi = base_speed_radps(p)
    wb_lo = base_speed_radps(p.with_dc_voltage(300.0))
    assert wb_lo / wb_hi == pytest.approx(300.0 / 360.0, rel=1e-9)
    t_hi, _ = torque_envelope(p, np.array([1.3 * wb_lo]))
    t_lo, _ = torque_envelope(p.with_dc_voltage(300.0), np.array([1.3 * wb_lo]))
    assert t_lo[0] < t_hi[0]


def test_bad_machines_are_reported():
    with pytest.raises(InputError, match="L_d"):
        IpmParameters(0.01, 3e-4, 1e-4, 0.05, 4, 300.0, 400.0)
    with pytest.raises(InputError, match="pole_pairs"):
        IpmParameters(0.01, 1e-4, 2e-4, 0.05, 0, 300.0, 400.0)
    # psi/L_d > I_max: finite max speed; a too low voltage for the rated speed is reported with numbers
    p = IpmParameters(0.0, 1e-4, 2e-4, 0.08, 4, 300.0, 200.0)
    assert math.isfinite(p.max_speed_radps)
    with pytest.raises(InputError, match=r"V_dc = 200 V too low"):
        ipm_map(p, 2.0 * p.max_speed_radps)
    with pytest.raises(InputError, match="dc_voltage_v"):
        ipm_from_rating(300.0, 150e3, 1500.0, -1.0)


@pytest.mark.parametrize(
    "make, message",
    [
        (
            lambda: IpmParameters(-0.01, 1e-4, 2e-4, 0.05, 4, 300.0, 400.0),
            "resistance_ohm = -0.01 must be a finite number >= 0",
        ),
        (lambda: IpmParameters(0.01, math.nan, 2e-4, 0.05, 4, 300.0, 400.0), "ld_h = nan must be a finite number > 0"),
        (
            lambda: IpmParameters(0.01, 1e-4, 2e-4, 0.05, 4, 300.0, math.inf),
            "dc_voltage_v = inf must be a finite number > 0",
        ),
        (lambda: ipm_from_rating(300.0, math.nan, 1500.0, 360.0), "peak_power_w = nan must be a finite number > 0"),
        (
            lambda: ipm_map(ipm_from_rating(300.0, 150e3, 1500.0, 360.0), 0.0),
            "max_speed_radps = 0.0 must be a finite number > 0",
        ),
    ],
)
def test_a_bad_number_gets_the_common_finite_number_message(make, message):
    """The IPM parameters are checked by the one finite-number check of core.arguments (its wording, the field)."""
    with pytest.raises(InputError) as err:
        make()
    assert err.value.message == message and err.value.field == message.split(" ")[0]


@settings(max_examples=25, deadline=None)
@given(
    ld=st.floats(2e-5, 5e-4),
    saliency=st.floats(1.0, 4.0),
    psi=st.floats(0.02, 0.15),
    i_max=st.floats(100.0, 1500.0),
    v_dc=st.floats(200.0, 900.0),
    r=st.floats(0.0, 0.03),
)
def test_envelope_within_limits_for_random_machines(ld, saliency, psi, i_max, v_dc, r):
    p = IpmParameters(r, ld, saliency * ld, psi, 4, i_max, v_dc)
    w_top = min(p.max_speed_radps, 6.0 * base_speed_radps(p))
    w = np.linspace(0.0, 0.98 * w_top, 25)
    tmax, tmin = torque_envelope(p, w)
    assert np.all(tmax >= 0) and np.all(tmin <= 0)
    assert np.all(np.diff(tmax) <= 1e-6 * tmax[0])  # never rises with speed
    op = operating_points(p, w, tmax)
    ok = op.feasible
    assert ok[np.abs(tmax) > 0].all()
    assert np.all(np.hypot(op.id_a, op.iq_a)[ok] <= i_max * (1 + 1e-6))
    assert np.all(np.hypot(op.vd_v, op.vq_v)[ok] <= p.voltage_max_v * (1 + 1e-6))


def test_drive_map_adds_inverter_losses():
    from evbench.components.inverter import SI_IGBT_400V, inverter_loss_w
    from evbench.components.machine.ipm import ipm_drive_map

    w_max = 12000 * RPM
    p = ipm_from_rating(300.0, 150e3, w_max, 380.0)
    m = ipm_map(p, w_max, 31, 41, power_limit_w=150e3)
    d = ipm_drive_map(p, w_max, SI_IGBT_400V, 31, 41, power_limit_w=150e3)
    np.testing.assert_array_equal(d.max_torque_nm, m.max_torque_nm)
    extra = d.loss_w - m.loss_w
    assert np.all(extra >= SI_IGBT_400V.fixed_loss_w - 1e-9)
    # at one grid point: the extra loss is the inverter loss at that point's current, modulation and power factor
    w, t = m.speed_radps[15], m.torque_nm[30]
    op = operating_points(p, w, t)
    i, v = float(np.hypot(op.id_a, op.iq_a)), float(np.hypot(op.vd_v, op.vq_v))
    pf = float(op.vd_v * op.id_a + op.vq_v * op.iq_a) / (i * v)
    assert bool(op.feasible) and 0.3 < pf <= 1.0
    assert extra[15, 30] == pytest.approx(float(inverter_loss_w(SI_IGBT_400V, i, 380.0, v / 190.0, pf)))
    assert 0.003 < m.peak_efficiency() - d.peak_efficiency() < 0.04
