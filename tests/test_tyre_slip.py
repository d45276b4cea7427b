"""Longitudinal tyre slip in the longitudinal kernels: closed forms of kappa = F_x / K_xk, the power-limited
top speed with slip, the WLTC slip energy from the recorded channels, and the setting that turns it off."""

from __future__ import annotations

import numpy as np
import pytest

from evbench.components.tire.family import tires_for_vehicle
from evbench.components.tire_slip import AxleSlip, capacity_slip, slip_power, slip_ratio, wheel_speed
from evbench.core.units import G_MPS2
from evbench.maneuvers.cycles import Cycle
from evbench.maneuvers.drive import accel_batch, drive
from evbench.models.longitudinal import LongitudinalSettings
from evbench.models.longitudinal_params import pack_vehicles

RHO = LongitudinalSettings().air_density_kgpm3
NO_SLIP = LongitudinalSettings(tyre_slip=False)


def _rear_axle_stiffness_n(car) -> tuple[float, float]:
    """(K_xk of the rear axle = 2 K_xk(F_z / 2) from the tyre file, static rear axle load N)."""
    fz = car.mass.test_mass_kg * G_MPS2 * (1.0 - car.mass.front_axle_load_frac)
    return 2.0 * tires_for_vehicle(car)[1].slip_stiffness_n(0.5 * fz), fz


def test_slip_ratio_is_force_over_slip_stiffness(m3):
    k_axle, fz = _rear_axle_stiffness_n(m3)
    sl = pack_vehicles([m3]).slip
    s = AxleSlip(sl.k_per_load[0, 1], sl.k_slope[0, 1], sl.fz_static[0, 1], sl.kappa_peak[0, 1])
    for f_x in (500.0, 2000.0, -1500.0):
        assert slip_ratio(s, f_x, fz) == pytest.approx(f_x / k_axle, rel=1e-3)
    # a stiffness of 25-40 per unit load (MF 6.1 passenger-car tyre): 1-2 % slip at 0.4 F_z
    assert 25.0 < sl.k_per_load[0, 1] < 40.0
    # capped at the slip of the tyre's peak force (from its own MF curve, 0.05-0.2)
    assert 0.05 < s.kappa_peak < 0.2
    assert slip_ratio(s, 5.0 * fz, fz) == s.kappa_peak
    assert slip_ratio(s, -5.0 * fz, fz) == -s.kappa_peak
    # load transfer: K_xk at the transferred load follows the tyre file to first order
    tyre = tires_for_vehicle(m3)[1]
    fz_up = 1.2 * fz
    k_up = 2.0 * tyre.slip_stiffness_n(0.5 * fz_up)
    assert slip_ratio(s, 2000.0, fz_up) == pytest.approx(2000.0 / k_up, rel=3e-3)
    assert wheel_speed(30.0, 0.02) == pytest.approx(30.6)
    assert slip_power(2000.0, 30.0, 0.02) == pytest.approx(1200.0)
    # capacity-proportional axle forces
    kf, kr = capacity_slip(s, s, 3000.0, 1000.0, 3000.0, fz, fz)
    assert (kf, kr) == pytest.approx((750.0 / k_axle, 2250.0 / k_axle), rel=1e-3)


def test_power_limited_top_speed_with_slip_closed_form(m3):
    """Constant power P eta_gb at the machine: with slip the wheel force is P eta_gb / (v (1 + kappa)), i.e.
    the car without slip at the power P eta_gb / (1 + kappa); kappa = F_res / K_xk at the static load."""
    free = m3.with_changes({"max_speed_mps": 120.0, "drive_units.0.max_speed_radps": 4000.0})
    du = free.drive_units[0]
    p = du.peak_power_w * du.gearbox_efficiency
    cda, m, crr = free.aero.cda_m2, free.mass.test_mass_kg, free.tires.rolling_resistance_coefficient
    k_axle, _ = _rear_axle_stiffness_n(free)

    def surplus(v):
        f_res = 0.5 * RHO * cda * v * v + m * G_MPS2 * crr
        return p - f_res * v * (1.0 + f_res / k_axle)

    lo, hi = 50.0, 120.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if surplus(mid) > 0 else (lo, mid)
    with_slip = accel_batch([free])["top_speed_kmh"][0]
    without = accel_batch([free], NO_SLIP)["top_speed_kmh"][0]
    assert with_slip == pytest.approx(lo * 3.6, abs=0.1)  # the 0.05 m/s speed grid
    assert 0.2 < without - with_slip < 2.0  # km/h: a measurable, small loss


def test_wltc_slip_energy_from_the_recorded_channels(m3):
    """E_slip = sum F_drive v kappa dt with kappa read from the machine speed channel (w r / (i v) - 1), and
    kappa = F_drive / (K_xk(F_z) F_z) with the load transfer of the step's acceleration."""
    r = drive(m3, "wltc_class3b")
    ch = r.channels
    du = m3.drive_units[0]
    radius = m3.tires.rear.dynamic_radius_m
    v = ch["speed_mps"]
    vm = 0.5 * (v[1:] + v[:-1])
    dt = np.diff(r.cycle.time_s)
    f_x = ch["wheel_force_n"][1:]
    moving = vm > 0.5
    f_drive = np.where(f_x >= 0.0, f_x, f_x + ch["friction_brake_power_w"][1:] / np.maximum(vm, 1e-9))
    kappa = ch["motor_speed_rear_radps"][1:] * radius / (du.gear_ratio * np.maximum(vm, 1e-9)) - 1.0
    kappa = np.where(moving, kappa, 0.0)
    e_slip = np.sum(f_drive * vm * kappa * dt) / 3.6e6
    assert r.energy_breakdown_kwh["tyre_slip"] == pytest.approx(e_slip, rel=2e-3)
    # the machine turns faster when driving, slower when regenerating
    drv = moving & (f_drive > 200.0)
    reg = moving & (f_drive < -200.0)
    assert np.all(kappa[drv] > 0.0) and np.all(kappa[reg] < 0.0)
    # kappa against the closed form at the step's rear axle load (load transfer with the step's acceleration)
    tyre = tires_for_vehicle(m3)[1]
    h, wb, lf = m3.mass.cg_height_m, m3.dimensions.wheelbase_m, m3.mass.front_axle_load_frac
    mass = m3.mass.test_mass_kg
    fz_r = mass * (G_MPS2 * (1.0 - lf) + ch["accel_mps2"][1:] * h / wb)
    j = np.flatnonzero(drv)[::25]
    expected = np.array([f_drive[i] / (2.0 * tyre.slip_stiffness_n(0.5 * fz_r[i])) for i in j])
    assert kappa[j] == pytest.approx(expected, rel=5e-3)


def test_slip_energy_share_and_off_setting(fleet):
    """Slip costs 0.25-0.75 % of the wheel traction energy on the WLTC (AWD cars that share the force ~0.3 %); off: no slip energy, the machines
    turn at v i / r exactly, and consumption and 0-100 km/h are lower."""
    for car in fleet.values():
        on = drive(car, "wltc_class3b", LongitudinalSettings(record=False))
        off = drive(car, "wltc_class3b", LongitudinalSettings(record=False, tyre_slip=False))
        share = on.energy_breakdown_kwh["tyre_slip"] / on.energy_breakdown_kwh["wheel_traction"]
        assert 0.0025 < share < 0.0075, car.id
        assert off.energy_breakdown_kwh["tyre_slip"] == 0.0
        assert on.consumption_battery_kwh_100km > off.consumption_battery_kwh_100km, car.id
    m3 = fleet["tesla_m3_srp_2021"]
    r = drive(m3, "wltc_class3b", NO_SLIP)
    v = r.channels["speed_mps"]
    vm = 0.5 * (v[1:] + v[:-1])
    w = vm / m3.tires.rear.dynamic_radius_m * m3.drive_units[0].gear_ratio
    assert np.array_equal(r.channels["motor_speed_rear_radps"][1:][vm > 0], w[vm > 0])
    cars = list(fleet.values())
    t_on = accel_batch(cars)["accel_0_100_s"]
    t_off = accel_batch(cars, NO_SLIP)["accel_0_100_s"]
    assert np.all(t_on > t_off)
    assert np.all(t_on / t_off - 1.0 < 0.03)


def test_full_throttle_awd_levels_off_at_the_top_speed_metric(awd):
    """AWD, two axles slipping: the full-throttle trace settles at the top-speed metric (1 %)."""
    t = np.arange(0.0, 400.0, 1.0)
    r = drive(awd, Cycle("full_throttle", t, np.minimum(2.0 * t, 300 / 3.6), np.zeros_like(t)))
    end_kmh = r.channels["speed_mps"][-1] * 3.6
    assert end_kmh == pytest.approx(accel_batch([awd])["top_speed_kmh"][0], rel=0.01)
    p = r.channels["battery_power_w"][-30:]
    assert p.min() > 0 and p.max() - p.min() < 0.01 * p.max()


def test_sheet_max_motor_speed_includes_the_slip_at_top_speed(m3, awd):
    """The spec sheet's max motor speed is the motor speed at the published top speed with the wheel speed
    v_top (1 + kappa_top), kappa_top = F_res / K_xk (level road, static load; AWD: shares by peak power)."""
    du = m3.drive_units[0]
    v_top = m3.max_speed_mps
    f_res = (
        0.5 * RHO * m3.aero.cda_m2 * v_top**2 + m3.mass.test_mass_kg * G_MPS2 * m3.tires.rolling_resistance_coefficient
    )
    k_axle, _ = _rear_axle_stiffness_n(m3)
    w_expected = v_top * (1.0 + f_res / k_axle) * du.gear_ratio / m3.tires.rear.dynamic_radius_m
    assert du.max_speed_radps == pytest.approx(w_expected, rel=2e-5)
    assert "tyre slip at top speed" in m3.estimated["drive_units.rear.max_speed_radps"]
    # both axles of the AWD car reach their max speed at the published top speed: the electronic limit binds
    for car in (m3, awd):
        r = accel_batch([car])
        assert r["top_speed_limited_by"][0] == "electronic limit"
        assert r["top_speed_kmh"][0] == pytest.approx(car.max_speed_mps * 3.6)


def _accel_dev_pct(cars: list, settings: LongitudinalSettings | None = None) -> np.ndarray:
    real = np.array([c.real.accel_0_100_s for c in cars])
    return (np.asarray(accel_batch(cars, settings)["accel_0_100_s"]) / real - 1.0) * 100.0


@pytest.mark.slow
def test_0_100_validation_figures_with_and_without_slip(fleet):
    """The published 0-100 km/h figures (with the curb-mass estimate on outer volume): shipped mean / MAPE
    -6.7 / 9.1 % with the slip, -7.6 / 9.8 % without it (the model before); hold-out (the first 14 cars, on
    which the slip was measured) -6.5 / 6.8 % and -7.5 / 7.7 %; the whole hold-out sheet (20 cars) -5.1 / 6.3 %
    and -6.1 / 7.0 %."""
    from pathlib import Path

    from evbench.params.spec_sheet import read_spec_sheet

    holdout = Path(__file__).resolve().parents[1] / "benchmarks" / "data" / "holdout_fleet.csv"
    held = [c for c in read_spec_sheet(holdout).values() if c.real.accel_0_100_s]
    sheets = {
        "shipped": [c for c in fleet.values() if c.real.accel_0_100_s],
        "hold-out 14": held[:14],
        "hold-out": held,
    }
    expected = {
        "shipped": ((-6.7, 9.1), (-7.6, 9.8)),
        "hold-out 14": ((-6.5, 6.8), (-7.5, 7.7)),
        "hold-out": ((-5.1, 6.3), (-6.1, 7.0)),
    }
    for name, cars in sheets.items():
        for settings, (mean, mape) in zip((None, NO_SLIP), expected[name], strict=True):
            d = _accel_dev_pct(cars, settings)
            assert d.mean() == pytest.approx(mean, abs=0.06), name
            assert np.abs(d).mean() == pytest.approx(mape, abs=0.06), name


def test_loading_and_one_car_cycle_use_the_small_kernels(m3, monkeypatch):
    """The peak-slip scan evaluates the pure-longitudinal tyre kernel, not the combined-slip one, and a
    single-car cycle or 0-100 run is the per-variant simulation without the parallel kernel (same results:
    see test_longitudinal.py::test_batch_equals_single)."""
    import evbench.components.tire.magic_formula as mf
    import evbench.maneuvers.acceleration as acceleration
    import evbench.models.longitudinal as lm
    from evbench.components.tire_slip import PEAK_SCAN, axle_slip_params

    tyre = tires_for_vehicle(m3)[1]
    fz = 4500.0
    expected = float(PEAK_SCAN[int(np.argmax(np.asarray(tyre.forces(fz, PEAK_SCAN, 0.0).fx_n)))])

    def forbidden(*args, **kwargs):
        raise AssertionError("kernel not expected on this path")

    monkeypatch.setattr(mf, "mf_forces_array", forbidden)
    monkeypatch.setattr(lm, "cycle_kernel", forbidden)
    monkeypatch.setattr(acceleration, "accel_kernel", forbidden)
    assert axle_slip_params(tyre, fz)[2] == expected
    assert drive(m3, "wltc_class3b").status == "ok"
    assert 4.0 < accel_batch([m3])["accel_0_100_s"][0] < 7.0
