"""Ride scenarios and runners: 7-DOF car on a road, ISO 2631 comfort, seed-002 and seed-001 comparisons.

* :func:`ride` runs one vehicle (or :class:`FullCarParams`) over a road at constant speed with a passive,
  SAS-controlled hydraulic active, or skyhook/groundhook semi-active suspension -> :class:`RideResult`.
* :func:`compare_conversion` reproduces the study of seed 002: passive 60:40, passive 40:60 and SAS active
  40:60 weight distribution, printed in the form of its Table 4.
* :func:`compare_in_wheel` compares on-board and in-wheel motors (added unsprung mass) on the sine-wave road
  of seed 001, body acceleration and tyre load r.m.s. versus speed (steady-state frequency response).
* :func:`tune_sas` is seed 002's systematic gain tuning (Table 1 grid of K x B, then C_d, then P).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cache

import numpy as np
import yaml

from ..components import iso2631
from ..components.hydraulic_actuator import HydraulicActuatorParams
from ..components.road import RoadProfile, road_from_spec, wheel_inputs
from ..control.active_suspension import (
    SasGains,
    closed_loop_is_stable,
    default_semi_active_gains,
    groundhook_gain_matrix,
    sas_gain_matrix,
    skyhook_gain_matrix,
)
from ..core.errors import InputError
from ..core.units import KMH_PER_MPS
from ..data.registry import data_path, names
from ..models import ride as rm

SUSPENSIONS = ("passive", "sas", "skyhook", "groundhook")
ACTUATORS = ("hydraulic", "ideal", "semi-active")
RIDE_METRIC_KEYS = (
    "body_vertical_accel_rms_mps2", "ride_weighted_accel_rms_mps2", "jerk_rms_mps3",
    "body_vertical_displacement_rms_m", "roll_rate_rms_radps", "roll_angle_rms_rad", "pitch_rate_rms_radps",
    "pitch_angle_rms_rad", "suspension_travel_rms_m", "dynamic_tire_load_ratio",
)  # fmt: skip
ROAD_FADE_IN_M = 10.0  # random and sine profiles are faded in over the first metres (no step at t = 0)
SETTLE_S = 1.0  # the first second is excluded from the metrics (start transient)
# seed 001 names the EMRAX 228 as its in-wheel machine; its mass is blank in the seed text. 12.3 kg is the
# manufacturer's catalogue mass of the EMRAX 228 (assumption, override with added_unsprung_mass_kg).
IN_WHEEL_MOTOR_MASS_KG = 12.3
SINE_AMPLITUDE_M = 0.01  # seed 001 prints A = 0.1 m with lambda = 0.8 m (20 cm peak-to-peak every 0.8 m is
# not drivable; read as a garbled 0.01 m). Linear responses scale with A; the in-wheel / on-board ratio does not.
SINE_WAVELENGTH_M = 0.8


# ----------------------------------------------------------------------------------------------------------
# parameters
# ----------------------------------------------------------------------------------------------------------


def full_car_from_vehicle(vehicle) -> rm.FullCarParams:
    """7-DOF parameters of a :class:`~evbench.params.Vehicle` (chassis per axle, mass, dimensions, seat)."""
    ch, ms, dim = vehicle.chassis, vehicle.mass, vehicle.dimensions
    mu_f, mu_r = ch.front.unsprung_mass_kg, ch.rear.unsprung_mass_kg
    sprung = ms.test_mass_kg - 2 * mu_f - 2 * mu_r
    if sprung <= 0:
        raise InputError(f"sprung mass {sprung:.1f} kg <= 0 (unsprung masses too large)", source=vehicle.id,
                         field="chassis.*.unsprung_mass_kg")  # fmt: skip
    sprung_front = ms.test_mass_kg * ms.front_axle_load_frac - 2 * mu_f
    if not (0 < sprung_front < sprung):
        raise InputError("front axle load leaves no sprung load on an axle", source=vehicle.id,
                         field="mass.front_axle_load_frac")  # fmt: skip
    L = dim.wheelbase_m
    b = L * sprung_front / sprung  # CG to rear axle from the sprung axle loads
    a = L - b

    def pair(f, r):
        return (f, f, r, r)

    return rm.FullCarParams(
        sprung_mass_kg=sprung,
        roll_inertia_kgm2=ch.roll_inertia_kgm2,
        pitch_inertia_kgm2=ch.pitch_inertia_kgm2,
        cg_to_front_axle_m=a,
        cg_to_rear_axle_m=b,
        track_front_m=dim.track_front_m,
        track_rear_m=dim.track_rear_m,
        spring_n_per_m=pair(ch.front.spring_rate_n_per_m, ch.rear.spring_rate_n_per_m),
        damper_bump_ns_per_m=pair(ch.front.damper_bump_ns_per_m, ch.rear.damper_bump_ns_per_m),
        damper_rebound_ns_per_m=pair(ch.front.damper_rebound_ns_per_m, ch.rear.damper_rebound_ns_per_m),
        tire_stiffness_n_per_m=pair(ch.front.tire_vertical_stiffness_n_per_m, ch.rear.tire_vertical_stiffness_n_per_m),
        unsprung_mass_kg=pair(mu_f, mu_r),
        tire_damping_ns_per_m=pair(ch.front.tire_vertical_damping_ns_per_m, ch.rear.tire_vertical_damping_ns_per_m),
        anti_roll_bar_front_nm_per_rad=ch.front.anti_roll_bar_nm_per_rad,
        anti_roll_bar_rear_nm_per_rad=ch.rear.anti_roll_bar_nm_per_rad,
        seat_x_from_cg_m=a - ch.seat_x_from_front_axle_m,
        seat_y_m=ch.seat_y_m,
        name=vehicle.id,
    )


def ride_parameter_sets() -> list[str]:
    """Names of the shipped ride parameter sets (``data/ride/*.yaml``)."""
    return names("ride", ".yaml")


@cache
def _load_set(name: str) -> dict:
    if name not in ride_parameter_sets():
        raise InputError(f"unknown ride parameter set {name!r}; accepted: {', '.join(ride_parameter_sets())}",
                         field="parameter_set")  # fmt: skip
    with data_path(f"ride/{name}.yaml").open(encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def parameter_set(name: str, front_rear: tuple[float, float] | None = None) -> rm.FullCarParams:
    """Full-car parameters of a shipped set; ``front_rear`` (e.g. (40, 60)) sets the weight distribution."""
    d = _load_set(name)
    v = d["vehicle"]
    fr = front_rear or tuple(d["weight_distributions"]["before_conversion"])
    if len(fr) != 2 or min(fr) <= 0:
        raise InputError(f"weight distribution {fr} must be two positive numbers", field="front_rear")
    front_frac = fr[0] / (fr[0] + fr[1])
    L = float(v["wheelbase_m"])
    c = float(v["damper_ns_per_m"])
    return rm.FullCarParams(
        sprung_mass_kg=float(v["sprung_mass_kg"]),
        roll_inertia_kgm2=float(v["roll_inertia_kgm2"]),
        pitch_inertia_kgm2=float(v["pitch_inertia_kgm2"]),
        cg_to_front_axle_m=L * (1 - front_frac),  # seed 002 eqs. 28-29: W_f = W L_r / L
        cg_to_rear_axle_m=L * front_frac,
        track_front_m=float(v["track_front_m"]),
        track_rear_m=float(v["track_rear_m"]),
        spring_n_per_m=float(v["spring_n_per_m"]),
        damper_bump_ns_per_m=c,
        damper_rebound_ns_per_m=c,
        tire_stiffness_n_per_m=float(v["tire_stiffness_n_per_m"]),
        unsprung_mass_kg=float(v["unsprung_mass_kg"]),
        anti_roll_bar_front_nm_per_rad=float(v["anti_roll_bar_nm_per_rad"]),
        anti_roll_bar_rear_nm_per_rad=float(v["anti_roll_bar_nm_per_rad"]),
        seat_x_from_cg_m=L * (1 - front_frac) - float(v["seat_x_from_front_axle_m"]),
        seat_y_m=float(v["seat_y_m"]),
        name=f"{name} {fr[0]:g}:{fr[1]:g}",
        notes=dict(d.get("estimated", {})),
    )


def actuator_of_set(name: str) -> HydraulicActuatorParams:
    """Hydraulic actuator parameters of a shipped set."""
    return HydraulicActuatorParams(**{k: float(v) for k, v in _load_set(name)["actuator"].items()})


def sas_gains_of_set(name: str) -> SasGains:
    """Tuned SAS gains of a shipped set."""
    g = _load_set(name)["sas_gains"]
    return SasGains.uniform(float(g["k"]), float(g["b"]), float(g["c_d_ns_per_m"]), float(g["p_force"]))


# ----------------------------------------------------------------------------------------------------------
# scenario and result
# ----------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RideScenario:
    """Constant-speed run over a road (solver settings kept apart from the vehicle).

    ``suspension``: passive | sas | skyhook | groundhook; ``actuator``: hydraulic (SAS default), ideal (force
    source), semi-active (skyhook/groundhook default: damper clipped to dissipation).
    """

    road: str = "iso8608:C"
    speed_mps: float = 80.0 / KMH_PER_MPS
    duration_s: float = 30.0
    dt_s: float = 1e-3
    seed: int = 2631
    correlation: float = 0.0
    left_right_delay_s: float = 0.0  # > 0: right track = left track delayed (seed 002 eqs. 33-34)
    suspension: str = "passive"
    actuator: str | None = None
    asymmetric_dampers: bool = True
    tire_liftoff: bool = True
    solver: str = "rk4"  # rk4 (fixed step, any model) | exact (FOH discretisation, linear passive model only)

    @property
    def is_linear(self) -> bool:
        """Passive with symmetric dampers and no lift-off: the linear 7-DOF model applies exactly."""
        return self.suspension == "passive" and not self.asymmetric_dampers and not self.tire_liftoff

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed_mps) and self.speed_mps > 0):
            raise InputError(f"speed {self.speed_mps * KMH_PER_MPS:g} km/h must be > 0", field="--speed")
        if not (math.isfinite(self.duration_s) and 2 * SETTLE_S < self.duration_s <= 3600):
            raise InputError(f"duration {self.duration_s} s outside ({2 * SETTLE_S}, 3600]", field="--duration")
        if not (math.isfinite(self.dt_s) and 1e-5 <= self.dt_s <= 5e-3):
            raise InputError(f"time step {self.dt_s} s outside [1e-5, 5e-3]", field="dt_s")
        if not (math.isfinite(self.left_right_delay_s) and 0.0 <= self.left_right_delay_s <= 1.0):
            raise InputError(f"left/right delay {self.left_right_delay_s} s outside [0, 1]", field="left_right_delay_s")
        if self.suspension not in SUSPENSIONS:
            raise InputError(f"suspension {self.suspension!r}; accepted: {', '.join(SUSPENSIONS)}",
                             field="--suspension")  # fmt: skip
        if self.actuator is not None and self.actuator not in ACTUATORS:
            raise InputError(f"actuator {self.actuator!r}; accepted: {', '.join(ACTUATORS)}", field="--actuator")
        if self.solver not in ("rk4", "exact"):
            raise InputError(f"solver {self.solver!r}; accepted: rk4, exact", field="solver")
        if self.solver == "exact" and not self.is_linear:
            raise InputError("solver 'exact' needs a linear model (passive, symmetric dampers, no lift-off)",
                             field="solver")  # fmt: skip
        if self.suspension == "sas" and self.actuator == "semi-active":
            raise InputError("the SAS needs an active actuator: hydraulic or ideal", field="--actuator")

    @property
    def actuator_mode(self) -> str:
        """Actuator realisation used (resolved default)."""
        if self.suspension == "passive":
            return "none"
        if self.actuator:
            return self.actuator
        return "hydraulic" if self.suspension == "sas" else "semi-active"

    @property
    def sample_rate_hz(self) -> float:
        """Output sample rate, Hz."""
        return 1.0 / self.dt_s


CHANNELS = {
    "heave_m": rm.O_HEAVE, "roll_rad": rm.O_ROLL, "pitch_rad": rm.O_PITCH, "heave_vel_mps": rm.O_HEAVE_VEL,
    "roll_rate_radps": rm.O_ROLL_RATE, "pitch_rate_radps": rm.O_PITCH_RATE, "heave_accel_mps2": rm.O_HEAVE_ACC,
    "roll_accel_radps2": rm.O_ROLL_ACC, "pitch_accel_radps2": rm.O_PITCH_ACC, "seat_accel_mps2": rm.O_SEAT_ACC,
    **{f"travel_{c}_m": rm.O_TRAVEL + i for i, c in enumerate(rm.CORNERS)},
    **{f"tire_load_{c}_n": rm.O_TIRE + i for i, c in enumerate(rm.CORNERS)},
    **{f"actuator_force_{c}_n": rm.O_ACT_FORCE + i for i, c in enumerate(rm.CORNERS)},
    **{f"actuator_power_{c}_w": rm.O_ACT_POWER + i for i, c in enumerate(rm.CORNERS)},
    **{f"wheel_{c}_m": rm.O_WHEEL + i for i, c in enumerate(rm.CORNERS)},
}  # fmt: skip


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else 0.0


@dataclass
class RideResult:
    """Time histories (named channels) of one ride run with metrics; ``status`` is 'ok' or why it failed."""

    params: rm.FullCarParams
    scenario: RideScenario
    time_s: np.ndarray
    out: np.ndarray  # (n, N_OUT) kernel output
    road_z_m: np.ndarray  # (4, n)
    status: str = "ok"
    message: str = ""
    actuator: HydraulicActuatorParams | None = None  # set when the hydraulic actuator was used
    _metrics: dict[str, float] | None = field(default=None, repr=False)
    _details: dict[str, float] | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        """True if the simulation completed."""
        return self.status == "ok"

    def channel(self, name: str) -> np.ndarray:
        """One named channel (SI units, see :data:`CHANNELS`)."""
        if name not in CHANNELS:
            raise InputError(f"unknown channel {name!r}; accepted: {', '.join(CHANNELS)}", field="channel")
        return self.out[:, CHANNELS[name]]

    def _window(self) -> slice:
        return slice(int(round(SETTLE_S / self.scenario.dt_s)), self.time_s.size)

    @property
    def metrics(self) -> dict[str, float]:
        """The ride metric keys of ``evbench ride --json`` (r.m.s. after the settling second); {} if failed."""
        if not self.ok:
            return {}
        if self._metrics is None:
            self._compute()
        return dict(self._metrics)

    @property
    def details(self) -> dict[str, float]:
        """Further ISO 2631 and actuator figures (MTVV, VDV, crest factor, We roll/pitch, actuator limits)."""
        if not self.ok:
            return {}
        if self._details is None:
            self._compute()
        return dict(self._details)

    @property
    def comfort_category(self) -> str:
        """ISO 2631-1 Annex C reaction for the Wk-weighted seat r.m.s. ('' if failed)."""
        return iso2631.comfort_category(self.metrics["ride_weighted_accel_rms_mps2"]) if self.ok else ""

    def _compute(self) -> None:
        w = self._window()
        fs = self.scenario.sample_rate_hz
        o = self.out
        seat_w = iso2631.weight_signal("wk", o[:, rm.O_SEAT_ACC], fs)[w]
        jerk = np.gradient(o[:, rm.O_HEAVE_ACC], self.scenario.dt_s)[w]
        fz0 = self.params.static_tire_load_n
        dyn = o[w, rm.O_TIRE : rm.O_TIRE + 4]
        travel = o[w, rm.O_TRAVEL : rm.O_TRAVEL + 4]
        self._metrics = {
            "body_vertical_accel_rms_mps2": _rms(o[w, rm.O_HEAVE_ACC]),
            "ride_weighted_accel_rms_mps2": _rms(seat_w),
            "jerk_rms_mps3": _rms(jerk),
            "body_vertical_displacement_rms_m": _rms(o[w, rm.O_HEAVE]),
            "roll_rate_rms_radps": _rms(o[w, rm.O_ROLL_RATE]),
            "roll_angle_rms_rad": _rms(o[w, rm.O_ROLL]),
            "pitch_rate_rms_radps": _rms(o[w, rm.O_PITCH_RATE]),
            "pitch_angle_rms_rad": _rms(o[w, rm.O_PITCH]),
            "suspension_travel_rms_m": max(_rms(travel[:, i]) for i in range(4)),
            "dynamic_tire_load_ratio": float(max(_rms(dyn[:, i]) / fz0[i] for i in range(4))),
        }
        roll_w = iso2631.weight_signal("we", o[:, rm.O_ROLL_ACC], fs)[w]
        pitch_w = iso2631.weight_signal("we", o[:, rm.O_PITCH_ACC], fs)[w]
        power = o[w, rm.O_ACT_POWER : rm.O_ACT_POWER + 4]
        force = o[w, rm.O_ACT_FORCE : rm.O_ACT_FORCE + 4]
        mt = iso2631.mtvv(seat_w, fs)
        d = {
            "seat_wk_mtvv_mps2": mt,
            "seat_wk_mtvv_ratio": mt / self._metrics["ride_weighted_accel_rms_mps2"] if mt > 0 else 0.0,
            "seat_wk_vdv_mps175": iso2631.vdv(seat_w, fs),
            "seat_wk_crest_factor": iso2631.crest_factor(seat_w),
        }
        d.update({
            "roll_accel_we_rms_radps2": _rms(roll_w),
            "pitch_accel_we_rms_radps2": _rms(pitch_w),
            "suspension_travel_peak_m": float(np.max(np.abs(travel))),
            "tire_liftoff_fraction": float(np.mean(dyn <= -0.999 * fz0)),
            "actuator_force_peak_n": float(np.max(np.abs(force))),
            "actuator_force_rms_n": float(max(_rms(force[:, i]) for i in range(4))),
            "actuator_power_peak_w": float(np.max(power)) if power.size else 0.0,
            "actuator_mean_power_w": float(np.mean(power.sum(axis=1))),
            "actuator_stroke_peak_m": float(np.max(np.abs(travel))),
        })  # fmt: skip
        if self.actuator is not None:  # hydraulic: stall force P_s A_p and how close the run came to it
            d["actuator_force_limit_n"] = self.actuator.max_force_n
            d["actuator_force_peak_to_limit"] = d["actuator_force_peak_n"] / self.actuator.max_force_n
        self._details = d

    def to_dataframe(self):
        """All channels as a pandas DataFrame indexed by time_s."""
        import pandas as pd

        cols = {name: self.out[:, idx] for name, idx in CHANNELS.items()}
        for i, c in enumerate(rm.CORNERS):
            cols[f"road_{c}_m"] = self.road_z_m[i]
        return pd.DataFrame(cols, index=pd.Index(self.time_s, name="time_s"))

    def plot(self, channels: tuple[str, ...] = ("seat_accel_mps2", "heave_m", "roll_rad", "pitch_rad",
                                                 "travel_fl_m", "tire_load_fl_n")):  # fmt: skip
        """Time histories of ``channels``; returns (fig, axes)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(len(channels), 1, sharex=True, figsize=(8, 1.6 * len(channels) + 1))
        for ax, name in zip(np.atleast_1d(axes), channels, strict=True):
            ax.plot(self.time_s, self.channel(name), lw=0.7)
            ax.set_ylabel(name, fontsize=7)
            ax.grid(alpha=0.3)
        np.atleast_1d(axes)[-1].set_xlabel("time_s")
        s = self.scenario
        fig.suptitle(f"{self.params.name}: {s.road} at {s.speed_mps * KMH_PER_MPS:.0f} km/h, {s.suspension}")
        fig.tight_layout()
        return fig, axes


# ----------------------------------------------------------------------------------------------------------
# runner
# ----------------------------------------------------------------------------------------------------------


def _road_for(params: rm.FullCarParams, s: RideScenario) -> tuple[RoadProfile, np.ndarray, np.ndarray, np.ndarray]:
    n = int(round(s.duration_s / s.dt_s)) + 1
    t = np.arange(n) * s.dt_s
    length = params.wheelbase_m + s.speed_mps * s.duration_s + 5.0
    road = road_from_spec(s.road, length, seed=s.seed, correlation=s.correlation)
    if s.left_right_delay_s > 0:  # seed 002 eqs. 33-34: the right wheels meet the left profile later
        shifted = np.interp(road.x_m - s.speed_mps * s.left_right_delay_s, road.x_m, road.z_left_m)
        road = RoadProfile(road.name, road.x_m, road.z_left_m, shifted)
    if s.road.lower().startswith(("iso8608", "sine")):  # synthetic endless roads: fade in (no start step)
        ramp = np.clip(road.x_m / ROAD_FADE_IN_M, 0.0, 1.0)
        ramp = 0.5 - 0.5 * np.cos(math.pi * ramp)
        road = RoadProfile(road.name, road.x_m, road.z_left_m * ramp, road.z_right_m * ramp)
    else:  # bump, pothole, CSV: the front wheels reach the profile's start after the settling second
        offset = params.wheelbase_m + s.speed_mps * SETTLE_S
        road = RoadProfile(road.name, road.x_m + offset, road.z_left_m, road.z_right_m)
    zr, zrd = wheel_inputs(road, s.speed_mps, params.wheelbase_m, t)
    return road, t, zr, zrd


def _controller(params: rm.FullCarParams, s: RideScenario, sas: SasGains | None, semi=None):
    """Gain matrix, force-loop gain and semi-active damper range of the scenario's suspension."""
    G = np.zeros((4, 2 * rm.N_Q))
    semi_c = np.zeros((2, 4))
    p_force = 0.0
    if s.suspension == "sas":
        g = sas or SasGains()
        G, p_force = sas_gain_matrix(params, g), g.p_force
    elif s.suspension in ("skyhook", "groundhook"):
        sg = semi or default_semi_active_gains(params)
        G = (skyhook_gain_matrix if s.suspension == "skyhook" else groundhook_gain_matrix)(params, sg.c_ns_per_m)
        semi_c[0], semi_c[1] = sg.c_min_ns_per_m, sg.c_max_ns_per_m
    mode = {"none": rm.ACT_NONE, "ideal": rm.ACT_IDEAL, "hydraulic": rm.ACT_HYDRAULIC,
            "semi-active": rm.ACT_SEMI_ACTIVE}[s.actuator_mode]  # fmt: skip
    return G, float(p_force), semi_c, mode


def _run(params, s, zr, zrd, G, p_force, semi_c, mode, act: HydraulicActuatorParams) -> tuple[np.ndarray, int]:
    if s.solver == "exact":  # exact first-order-hold discretisation of the linear 7-DOF model
        out = rm.simulate_linear_full_car(params, zr, zrd, s.dt_s)
        finite = np.isfinite(out).all(axis=1)
        return out, int(zr.shape[1] if finite.all() else np.argmin(finite))
    out = np.zeros((zr.shape[1], rm.N_OUT))
    n_ok = rm.simulate_full_car_kernel(
        float(s.dt_s), np.ascontiguousarray(zr.T), np.ascontiguousarray(zrd.T), params.corner_array(), params.body_array(), int(mode), np.ascontiguousarray(G),
        float(p_force), semi_c, act.as_array(), mode != rm.ACT_NONE, bool(s.asymmetric_dampers),
        bool(s.tire_liftoff), out,
    )  # fmt: skip
    return out, int(n_ok)


def ride(
    vehicle_or_params,
    scenario: RideScenario | None = None,
    sas_gains: SasGains | None = None,
    semi_active_gains=None,
    actuator: HydraulicActuatorParams | None = None,
) -> RideResult:
    """Run one ride scenario on a Vehicle or FullCarParams -> :class:`RideResult` (status says if it failed).

    An ideal-actuator controller whose closed loop is unstable is reported with status 'unstable' and not run;
    a run whose state diverges (e.g. an unstable force loop) ends with status 'diverged'.
    """
    s = scenario or RideScenario()
    params = vehicle_or_params if isinstance(vehicle_or_params, rm.FullCarParams) else full_car_from_vehicle(
        vehicle_or_params)  # fmt: skip
    act = actuator or HydraulicActuatorParams()
    road, t, zr, zrd = _road_for(params, s)
    G, p_force, semi_c, mode = _controller(params, s, sas_gains, semi_active_gains)
    if mode == rm.ACT_IDEAL and not closed_loop_is_stable(params, G):
        return RideResult(
            params,
            s,
            t,
            np.zeros((t.size, rm.N_OUT)),
            zr,
            "unstable",
            "the controller makes the closed loop unstable (eigenvalue in the right half plane)",
        )
    out, n_ok = _run(params, s, zr, zrd, G, p_force, semi_c, mode, act)
    hyd = act if mode == rm.ACT_HYDRAULIC else None
    if n_ok < t.size:
        return RideResult(
            params,
            s,
            t,
            out,
            zr,
            "diverged",
            f"state diverged at t = {t[n_ok]:.3f} s (unstable controller or actuator loop?)",
            hyd,
        )
    return RideResult(params, s, t, out, zr, actuator=hyd)


def ride_batch(params: rm.FullCarParams, scenario: RideScenario, sas_gain_sets: list[SasGains],
               actuator: HydraulicActuatorParams | None = None) -> tuple[np.ndarray, list[str]]:  # fmt: skip
    """SAS variants on one road: metrics array (n_variants, len(RIDE_METRIC_KEYS)) and status per variant.

    Failed variants have a row of +inf (never NaN) and their status says why.
    """
    s = replace(scenario, suspension="sas")
    act = actuator or HydraulicActuatorParams()
    _, t, zr, zrd = _road_for(params, s)
    rows, status = np.full((len(sas_gain_sets), len(RIDE_METRIC_KEYS)), np.inf), []
    for k, g in enumerate(sas_gain_sets):
        G, p_force, semi_c, mode = _controller(params, s, g)
        if mode == rm.ACT_IDEAL and not closed_loop_is_stable(params, G):
            status.append("unstable")
            continue
        out, n_ok = _run(params, s, zr, zrd, G, p_force, semi_c, mode, act)
        if n_ok < t.size:
            status.append("diverged")
            continue
        res = RideResult(params, s, t, out, zr)
        rows[k] = [res.metrics[key] for key in RIDE_METRIC_KEYS]
        status.append("ok")
    return rows, status


# ----------------------------------------------------------------------------------------------------------
# seed 002: EV conversion, passive 60:40 / 40:60 vs SAS active 40:60 (Table 4)
# ----------------------------------------------------------------------------------------------------------

TABLE4_ROWS = (
    ("jerk_rms_mps3", "Jerk (m/s^3)"),
    ("body_vertical_accel_rms_mps2", "Vertical acceleration (m/s^2)"),
    ("body_vertical_displacement_rms_m", "Vertical displacement (m)"),
    ("roll_rate_rms_radps", "Roll rate (rad/s)"),
    ("roll_angle_rms_rad", "Roll angle (rad)"),
    ("pitch_rate_rms_radps", "Pitch rate (rad/s)"),
    ("pitch_angle_rms_rad", "Pitch angle (rad)"),
)


@dataclass
class ConversionComparison:
    """Seed-002 study: passive 60:40, passive 40:60, active 40:60 and the improvement over passive 40:60."""

    results: dict[str, RideResult]
    seed_table: dict[str, list[float]]

    def table(self):
        """DataFrame in the form of seed 002 Table 4 (plus the seed's values side by side)."""
        import pandas as pd

        rows = []
        for key, label in TABLE4_ROWS:
            p1 = self.results["passive_60_40"].metrics[key]
            p2 = self.results["passive_40_60"].metrics[key]
            a = self.results["active_40_60"].metrics[key]
            seed = self.seed_table.get(key, [math.nan] * 4)
            rows.append({"response": label, "key": key, "passive_60_40": p1, "passive_40_60": p2,
                         "active_40_60": a, "improvement_pct": 100.0 * (p2 - a) / p2 if p2 > 0 else 0.0,
                         "seed_passive_60_40": seed[0], "seed_passive_40_60": seed[1],
                         "seed_active_40_60": seed[2], "seed_improvement_pct": seed[3]})  # fmt: skip
        return pd.DataFrame(rows).set_index("response")

    def to_dataframe(self):
        """Same as :meth:`table`."""
        return self.table()

    def costs(self):
        """What the comfort gain costs (not in seed 002): travel, tyre load, Wk seat r.m.s., actuator force/power."""
        import pandas as pd

        rows = {}
        for name, r in self.results.items():
            m, d = r.metrics, r.details
            rows[name] = {
                "suspension_travel_rms_m": m["suspension_travel_rms_m"],
                "suspension_travel_peak_m": d["suspension_travel_peak_m"],
                "dynamic_tire_load_ratio": m["dynamic_tire_load_ratio"],
                "ride_weighted_accel_rms_mps2": m["ride_weighted_accel_rms_mps2"],
                "actuator_force_peak_n": d["actuator_force_peak_n"],
                "actuator_mean_power_w": d["actuator_mean_power_w"],
            }
        return pd.DataFrame(rows)

    @property
    def metrics(self) -> dict[str, float]:
        """Improvement % per response and the mean improvement (seed 002 reports 71.1 % overall)."""
        t = self.table()
        m = {f"improvement_{k}_pct": float(v) for k, v in zip(t["key"], t["improvement_pct"], strict=True)}
        m["improvement_mean_pct"] = float(t["improvement_pct"].mean())
        return m

    def plot(self):
        """Bars of the seven responses normalised by passive 40:60, and seat acceleration histories."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = self.table()
        fig, axes = plt.subplots(2, 1, figsize=(9, 7))
        x = np.arange(len(t))
        for k, col in enumerate(("passive_60_40", "passive_40_60", "active_40_60")):
            axes[0].bar(x + (k - 1) * 0.27, t[col] / t["passive_40_60"], 0.27, label=col)
        axes[0].set_xticks(x, [lbl.split(" (")[0] for lbl in t.index], rotation=20, fontsize=8)
        axes[0].set_ylabel("r.m.s. / passive 40:60")
        axes[0].legend(fontsize=8)
        for name, res in self.results.items():
            axes[1].plot(res.time_s, res.channel("heave_accel_mps2"), lw=0.6, label=name)
        axes[1].set_xlabel("time_s")
        axes[1].set_ylabel("body vertical accel (m/s^2)")
        axes[1].legend(fontsize=8)
        fig.tight_layout()
        return fig, axes


def conversion_scenario(set_name: str = "abubakar2014_ev_conversion") -> RideScenario:
    """The comparison scenario of a parameter set (road, speed, duration from its YAML)."""
    sc = _load_set(set_name)["scenario"]
    return RideScenario(road=sc["road"], speed_mps=float(sc["speed_kmh"]) / KMH_PER_MPS,
                        duration_s=float(sc["duration_s"]), correlation=float(sc.get("correlation", 0.0)),
                        left_right_delay_s=float(sc.get("left_right_delay_s", 0.0)),
                        asymmetric_dampers=False, tire_liftoff=False)  # fmt: skip


def compare_conversion(
    set_name: str = "abubakar2014_ev_conversion",
    scenario: RideScenario | None = None,
    sas_gains: SasGains | None = None,
    actuator: str = "hydraulic",
) -> ConversionComparison:
    """Run seed 002's study on a shipped parameter set (same road for all three cases)."""
    s = scenario or conversion_scenario(set_name)
    d = _load_set(set_name)
    before = tuple(d["weight_distributions"]["before_conversion"])
    after = tuple(d["weight_distributions"]["after_conversion"])
    act = actuator_of_set(set_name)
    gains = sas_gains or sas_gains_of_set(set_name)
    res = {
        "passive_60_40": ride(parameter_set(set_name, before), replace(s, suspension="passive")),
        "passive_40_60": ride(parameter_set(set_name, after), replace(s, suspension="passive")),
        "active_40_60": ride(parameter_set(set_name, after), replace(s, suspension="sas", actuator=actuator),
                             sas_gains=gains, actuator=act),
    }  # fmt: skip
    for name, r in res.items():
        if not r.ok:
            from ..core.errors import SimulationError

            raise SimulationError(f"{name}: {r.message}")
    return ConversionComparison(res, {k: list(v) for k, v in d.get("table4", {}).items()})


# ----------------------------------------------------------------------------------------------------------
# seed 001: in-wheel vs on-board motors on a sine-wave road
# ----------------------------------------------------------------------------------------------------------


def in_wheel_variant(params: rm.FullCarParams, added_unsprung_mass_kg: float) -> rm.FullCarParams:
    """Move a machine mass from the body to each wheel (total mass kept; inertias kept, assumption)."""
    if not (math.isfinite(added_unsprung_mass_kg) and added_unsprung_mass_kg >= 0):
        raise InputError(f"added unsprung mass {added_unsprung_mass_kg} kg must be >= 0", field="--added-mass")
    if params.sprung_mass_kg - 4 * added_unsprung_mass_kg <= 0:
        raise InputError("added unsprung mass leaves no sprung mass", field="--added-mass")
    return params.with_changes(
        sprung_mass_kg=params.sprung_mass_kg - 4 * added_unsprung_mass_kg,
        unsprung_mass_kg=tuple(m + added_unsprung_mass_kg for m in params.unsprung_mass_kg),
        name=f"{params.name} in-wheel (+{added_unsprung_mass_kg:g} kg/wheel)",
    )


def sine_road_response(params: rm.FullCarParams, speeds_mps: np.ndarray, amplitude_m: float,
                       wavelength_m: float) -> dict[str, np.ndarray]:  # fmt: skip
    """Steady-state r.m.s. responses to a sine road (both tracks in phase, rear delayed by L / v).

    Uses the linear model's frequency response at f = v / lambda: r.m.s. = |H| A / sqrt(2).
    """
    v = np.asarray(speeds_mps, dtype=float)
    if np.any(~np.isfinite(v)) or np.any(v <= 0):
        raise InputError("speeds must be > 0", field="--speeds")
    f = v / wavelength_m
    tau = params.wheelbase_m / v
    w = 2 * math.pi * f
    phasor = np.column_stack([np.ones_like(w), np.ones_like(w), np.exp(-1j * w * tau), np.exp(-1j * w * tau)])
    ss = rm.full_car_state_space(params)
    H = ss.frequency_response(f, phasor)
    amp = amplitude_m / math.sqrt(2.0)
    fz0 = params.static_tire_load_n
    ratio = np.abs(H[:, [ss.output_index(f"tire_load_{c}_n") for c in rm.CORNERS]]) * amp / fz0
    return {
        "frequency_hz": f,
        "body_accel_rms_mps2": np.abs(H[:, ss.output_index("heave_accel_mps2")]) * amp,
        "seat_accel_rms_mps2": np.abs(H[:, ss.output_index("seat_accel_mps2")]) * amp,
        "tire_load_ratio_front": ratio[:, :2].max(axis=1),
        "tire_load_ratio_rear": ratio[:, 2:].max(axis=1),
    }


@dataclass
class InWheelComparison:
    """On-board vs in-wheel machines on the sine road: r.m.s. body acceleration and tyre load vs speed."""

    speeds_mps: np.ndarray
    on_board: dict[str, np.ndarray]
    in_wheel: dict[str, np.ndarray]
    added_unsprung_mass_kg: float
    amplitude_m: float
    wavelength_m: float
    added_mass_source: str = "given"

    def to_dataframe(self):
        """One row per speed."""
        import pandas as pd

        d = {"speed_kmh": self.speeds_mps * KMH_PER_MPS, "frequency_hz": self.on_board["frequency_hz"]}
        for k in ("body_accel_rms_mps2", "seat_accel_rms_mps2", "tire_load_ratio_front", "tire_load_ratio_rear"):
            d[f"{k}_on_board"] = self.on_board[k]
            d[f"{k}_in_wheel"] = self.in_wheel[k]
        d["body_accel_increase_pct"] = 100 * (self.in_wheel["body_accel_rms_mps2"] / self.on_board[
            "body_accel_rms_mps2"] - 1)  # fmt: skip
        return pd.DataFrame(d)

    @property
    def metrics(self) -> dict[str, float]:
        """Peak body acceleration of both and the peak-to-peak increase (seed 001: up to +56 %)."""
        ob, iw = self.on_board["body_accel_rms_mps2"], self.in_wheel["body_accel_rms_mps2"]
        inc = 100 * (iw / ob - 1)
        return {
            "body_accel_rms_peak_on_board_mps2": float(ob.max()),
            "body_accel_rms_peak_in_wheel_mps2": float(iw.max()),
            "body_accel_peak_increase_pct": float(100 * (iw.max() / ob.max() - 1)),
            "body_accel_max_increase_pct": float(inc.max()),
            "speed_of_max_increase_kmh": float(self.speeds_mps[int(np.argmax(inc))] * KMH_PER_MPS),
            "tire_load_ratio_peak_on_board": float(max(self.on_board["tire_load_ratio_front"].max(),
                                                       self.on_board["tire_load_ratio_rear"].max())),
            "tire_load_ratio_peak_in_wheel": float(max(self.in_wheel["tire_load_ratio_front"].max(),
                                                       self.in_wheel["tire_load_ratio_rear"].max())),
            "added_unsprung_mass_kg": float(self.added_unsprung_mass_kg),
        }  # fmt: skip

    def plot(self):
        """Body acceleration and tyre-load r.m.s. vs speed for both layouts; returns (fig, axes)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        kmh = self.speeds_mps * KMH_PER_MPS
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
        axes[0].plot(kmh, self.on_board["body_accel_rms_mps2"], label="on-board")
        axes[0].plot(kmh, self.in_wheel["body_accel_rms_mps2"], label="in-wheel")
        axes[0].set_ylabel("body vertical accel r.m.s. (m/s^2)")
        for lay, d, ls in (("on-board", self.on_board, "-"), ("in-wheel", self.in_wheel, "--")):
            axes[1].plot(kmh, d["tire_load_ratio_front"], ls, label=f"{lay} front")
            axes[1].plot(kmh, d["tire_load_ratio_rear"], ls, label=f"{lay} rear")
        axes[1].set_ylabel("dynamic tyre load r.m.s. / static")
        axes[1].set_xlabel("speed (km/h)")
        for ax in axes:
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
        fig.suptitle(f"sine road A = {self.amplitude_m} m, lambda = {self.wavelength_m} m, "
                     f"+{self.added_unsprung_mass_kg:g} kg per wheel")  # fmt: skip
        fig.tight_layout()
        return fig, axes


def in_wheel_added_mass_kg(vehicle) -> tuple[float, str]:
    """Unsprung mass per wheel of four in-wheel machines replacing the vehicle's drive units, kg, and its source.

    Uses the powertrain layer's scaled in-wheel machine estimate
    (:func:`evbench.components.machine.scaled.added_unsprung_mass_kg`): four direct-drive machines share the
    vehicle's total wheel torque (motor torque x gear ratio) and power, two per axle. Falls back to the
    EMRAX 228 mass of seed 001 (:data:`IN_WHEEL_MOTOR_MASS_KG`) if that estimate is unavailable.
    """
    try:
        from ..components.machine.scaled import added_unsprung_mass_kg
        from ..params.vehicle import DriveUnit

        dus = vehicle.drive_units
        torque = sum(d.peak_torque_nm * d.gear_ratio for d in dus)
        power = sum(d.peak_power_w for d in dus)
        w_max = min(d.max_speed_radps / d.gear_ratio for d in dus)
        iw = DriveUnit.model_validate({**dus[0].model_dump(), "layout": "in_wheel", "peak_torque_nm": torque / 2,
                                       "peak_power_w": power / 2, "gear_ratio": 1.0, "max_speed_radps": w_max})  # fmt: skip
        m = float(added_unsprung_mass_kg(iw))
        if math.isfinite(m) and m > 0:
            return m, "scaled in-wheel machine estimate (components/machine/scaled.py), 4 machines"
    except Exception:  # noqa: BLE001 - any failure of the optional estimate falls back to the documented default
        pass
    return IN_WHEEL_MOTOR_MASS_KG, "EMRAX 228 catalogue mass (seed 001's in-wheel machine)"


def compare_in_wheel(
    vehicle_or_params,
    speeds_mps: np.ndarray | None = None,
    added_unsprung_mass_kg: float | None = None,
    amplitude_m: float = SINE_AMPLITUDE_M,
    wavelength_m: float = SINE_WAVELENGTH_M,
) -> InWheelComparison:
    """Seed-001 comparison: the vehicle as on-board layout vs the same car with a machine in each wheel.

    ``added_unsprung_mass_kg`` None: :func:`in_wheel_added_mass_kg` for a vehicle, the EMRAX 228 mass for
    bare :class:`FullCarParams`.
    """
    is_params = isinstance(vehicle_or_params, rm.FullCarParams)
    params = vehicle_or_params if is_params else full_car_from_vehicle(vehicle_or_params)
    source = "given"
    if added_unsprung_mass_kg is None:
        if is_params:
            added_unsprung_mass_kg, source = IN_WHEEL_MOTOR_MASS_KG, "EMRAX 228 catalogue mass (seed 001)"
        else:
            added_unsprung_mass_kg, source = in_wheel_added_mass_kg(vehicle_or_params)
    if not (amplitude_m > 0 and wavelength_m > 0):
        raise InputError("sine amplitude and wavelength must be > 0", field="--amplitude/--wavelength")
    v = np.linspace(1.0, 80.0, 159) / KMH_PER_MPS if speeds_mps is None else np.asarray(speeds_mps, dtype=float)
    iw = in_wheel_variant(params, added_unsprung_mass_kg)
    return InWheelComparison(v, sine_road_response(params, v, amplitude_m, wavelength_m),
                             sine_road_response(iw, v, amplitude_m, wavelength_m), added_unsprung_mass_kg,
                             amplitude_m, wavelength_m, source)  # fmt: skip


# ----------------------------------------------------------------------------------------------------------
# seed 002 §3.2: systematic SAS gain tuning (outer loop K x B grid, then C_d, then P)
# ----------------------------------------------------------------------------------------------------------

TABLE1_K = (0.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6)  # rows of seed 002 Table 1 (K_z)
TABLE1_B = (0.0, 10.0, 100.0, 1e3, 1e4, 1e5)  # columns (B_z)
TABLE2_CD = tuple(float(c) for c in range(0, 1001, 100))
TABLE3_P = tuple(float(p) for p in range(0, 21))
CRMS_KEYS = ("body_vertical_accel_rms_mps2", "body_vertical_displacement_rms_m", "roll_rate_rms_radps",
             "roll_angle_rms_rad", "pitch_rate_rms_radps", "pitch_angle_rms_rad")  # fmt: skip


@dataclass
class SasTuning:
    """Result of :func:`tune_sas`: the three stage tables (CRMS per candidate) and the chosen gains."""

    outer: object  # DataFrame K x B of CRMS (Table 1 layout)
    inner_cd: object  # Series C_d -> CRMS (Table 2)
    inner_p: object  # Series P -> CRMS (Table 3)
    best: SasGains
    best_crms: float
    failed: list[str]

    @property
    def metrics(self) -> dict[str, float]:
        """Chosen gains and their CRMS."""
        return {"k": self.best.k_heave_n_per_m, "b": self.best.b_heave_ns_per_m, "c_d_ns_per_m": self.best.c_d_ns_per_m,
                "p_force": self.best.p_force, "crms": self.best_crms}  # fmt: skip

    def to_dataframe(self):
        """The outer-loop table."""
        return self.outer

    def plot(self):
        """CRMS maps of the three stages; returns (fig, axes)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
        im = axes[0].imshow(np.log10(np.clip(self.outer.to_numpy(dtype=float), 1e-6, 1e6)), aspect="auto")
        axes[0].set_xticks(range(len(self.outer.columns)), [f"{c:g}" for c in self.outer.columns], fontsize=7)
        axes[0].set_yticks(range(len(self.outer.index)), [f"{c:g}" for c in self.outer.index], fontsize=7)
        axes[0].set_xlabel("B")
        axes[0].set_ylabel("K")
        fig.colorbar(im, ax=axes[0], label="log10 CRMS")
        axes[1].plot(self.inner_cd.index, self.inner_cd.values, "o-")
        axes[1].set_xlabel("C_d (N s/m)")
        axes[2].plot(self.inner_p.index, self.inner_p.values, "o-")
        axes[2].set_xlabel("P")
        for ax in axes[1:]:
            ax.set_ylabel("CRMS")
        fig.tight_layout()
        return fig, axes


def sas_outer_grid(params: rm.FullCarParams, scenario: RideScenario, passive_metrics: dict[str, float],
                   k_values=TABLE1_K, b_values=TABLE1_B, c_d: float = 0.0, p_force: float = 18.0,
                   actuator: HydraulicActuatorParams | None = None) -> tuple[np.ndarray, list[str]]:  # fmt: skip
    """CRMS of the K x B grid (seed 002 Table 1: 7 x 6 = 42 runs), shape (len(k), len(b)); inf if failed."""
    gains = [SasGains.uniform(k, b, c_d, p_force) for k in k_values for b in b_values]
    rows, status = ride_batch(params, scenario, gains, actuator)
    return _crms(rows, passive_metrics).reshape(len(k_values), len(b_values)), status


def _crms(rows: np.ndarray, passive: dict[str, float]) -> np.ndarray:
    """Combined r.m.s.: mean over CRMS_KEYS of active / passive (1 = passive level)."""
    idx = [RIDE_METRIC_KEYS.index(k) for k in CRMS_KEYS]
    ref = np.array([max(passive[k], 1e-300) for k in CRMS_KEYS])
    with np.errstate(invalid="ignore"):
        c = np.mean(rows[:, idx] / ref, axis=1)
    return np.where(np.isfinite(c), c, np.inf)


def tune_sas(
    params: rm.FullCarParams,
    scenario: RideScenario | None = None,
    k_values=TABLE1_K,
    b_values=TABLE1_B,
    cd_values=TABLE2_CD,
    p_values=TABLE3_P,
    actuator: HydraulicActuatorParams | None = None,
) -> SasTuning:
    """Seed 002's systematic tuning: grid K x B (same for heave/roll/pitch), then C_d, then P; minimum CRMS."""
    import pandas as pd

    s = replace(scenario or RideScenario(duration_s=10.0), suspension="sas")
    passive = ride(params, replace(s, suspension="passive")).metrics
    grid, st = sas_outer_grid(params, s, passive, k_values, b_values, actuator=actuator)
    failed = [f"K={k:g} B={b:g}: {x}" for (k, b), x in zip([(k, b) for k in k_values for b in b_values], st,
                                                          strict=True) if x != "ok"]  # fmt: skip
    i, j = np.unravel_index(int(np.argmin(grid)), grid.shape)
    k_best, b_best = k_values[i], b_values[j]
    rows, st = ride_batch(params, s, [SasGains.uniform(k_best, b_best, c, 18.0) for c in cd_values], actuator)
    cd_crms = _crms(rows, passive)
    failed += [f"C_d={c:g}: {x}" for c, x in zip(cd_values, st, strict=True) if x != "ok"]
    cd_best = cd_values[int(np.argmin(cd_crms))]
    rows, st = ride_batch(params, s, [SasGains.uniform(k_best, b_best, cd_best, p) for p in p_values], actuator)
    p_crms = _crms(rows, passive)
    failed += [f"P={p:g}: {x}" for p, x in zip(p_values, st, strict=True) if x != "ok"]
    p_best = p_values[int(np.argmin(p_crms))]
    return SasTuning(
        outer=pd.DataFrame(grid, index=pd.Index(k_values, name="K"), columns=pd.Index(b_values, name="B")),
        inner_cd=pd.Series(cd_crms, index=pd.Index(cd_values, name="C_d")),
        inner_p=pd.Series(p_crms, index=pd.Index(p_values, name="P")),
        best=SasGains.uniform(k_best, b_best, cd_best, p_best),
        best_crms=float(np.min(p_crms)),
        failed=failed,
    )


# ----------------------------------------------------------------------------------------------------------
# frequency responses of the linear 7-DOF model (transmissibility)
# ----------------------------------------------------------------------------------------------------------


@dataclass
class FrequencyResponse:
    """|H| per unit road displacement of the linear 7-DOF model (both tracks in phase, rear delayed by L/v)."""

    params: rm.FullCarParams
    frequency_hz: np.ndarray
    speed_mps: float | None
    magnitude: dict[str, np.ndarray]

    def to_dataframe(self):
        """One row per frequency."""
        import pandas as pd

        return pd.DataFrame({"frequency_hz": self.frequency_hz, **self.magnitude})

    @property
    def metrics(self) -> dict[str, float]:
        """Peak heave transmissibility and its frequency."""
        h = self.magnitude["heave_transmissibility"]
        k = int(np.argmax(h))
        return {
            "heave_transmissibility_peak": float(h[k]),
            "heave_transmissibility_peak_hz": float(self.frequency_hz[k]),
        }

    def plot(self):
        """Transmissibility, seat acceleration and tyre load per unit road input; returns (fig, axes)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
        f = self.frequency_hz
        axes[0].loglog(f, self.magnitude["heave_transmissibility"], label="heave z_b / z_r")
        axes[0].loglog(f, self.magnitude["wheel_fl_transmissibility"], label="wheel FL z_u / z_r")
        axes[1].loglog(f, self.magnitude["seat_accel_per_m"], label="seat accel per m road")
        axes[2].loglog(f, self.magnitude["tire_load_fl_ratio_per_m"], label="FL dyn. tyre load / static per m")
        axes[2].loglog(f, self.magnitude["tire_load_rl_ratio_per_m"], label="RL dyn. tyre load / static per m")
        axes[2].set_xlabel("frequency (Hz)")
        for ax in axes:
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3, which="both")
        sp = "" if self.speed_mps is None else f", rear delayed at {self.speed_mps * KMH_PER_MPS:.0f} km/h"
        fig.suptitle(f"{self.params.name}: linear 7-DOF frequency response{sp}")
        fig.tight_layout()
        return fig, axes


def frequency_response(params: rm.FullCarParams, frequency_hz: np.ndarray | None = None,
                       speed_mps: float | None = None) -> FrequencyResponse:  # fmt: skip
    """|H| of the linear 7-DOF model to a unit road input under all wheels (rear delayed if a speed is given)."""
    f = np.geomspace(0.3, 30.0, 300) if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
    if np.any(f <= 0) or not np.all(np.isfinite(f)):
        raise InputError("frequencies must be finite and > 0 Hz", field="frequency_hz")
    ph = np.ones((f.size, 4), complex)
    if speed_mps is not None:
        if not (math.isfinite(speed_mps) and speed_mps > 0):
            raise InputError(f"speed {speed_mps} m/s must be > 0", field="speed")
        ph[:, 2:] = np.exp(-2j * math.pi * f * params.wheelbase_m / speed_mps)[:, None]
    ss = rm.full_car_state_space(params)
    H = ss.frequency_response(f, ph)
    fz0 = params.static_tire_load_n
    # wheel displacement = body corner heave (eqs. 1-4) + suspension travel
    x, y = params.corner_x_m, params.corner_y_m
    body_corner_fl = (H[:, ss.output_index("heave_m")] + y[0] * H[:, ss.output_index("roll_rad")]
                      - x[0] * H[:, ss.output_index("pitch_rad")])  # fmt: skip
    wheel_fl = body_corner_fl + H[:, ss.output_index("travel_fl_m")]
    mag = {
        "heave_transmissibility": np.abs(H[:, ss.output_index("heave_m")]),
        "pitch_per_m_rad": np.abs(H[:, ss.output_index("pitch_rad")]),
        "wheel_fl_transmissibility": np.abs(wheel_fl),
        "seat_accel_per_m": np.abs(H[:, ss.output_index("seat_accel_mps2")]),
        "tire_load_fl_ratio_per_m": np.abs(H[:, ss.output_index("tire_load_fl_n")]) / fz0[0],
        "tire_load_rl_ratio_per_m": np.abs(H[:, ss.output_index("tire_load_rl_n")]) / fz0[2],
    }
    return FrequencyResponse(params, f, speed_mps, mag)
