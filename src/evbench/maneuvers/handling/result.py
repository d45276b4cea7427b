"""Result of a handling manoeuvre: named channels, metrics (finite floats), status, DataFrame, plot."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...models.double_track import WHEELS, A, S
from .simulate import STATUS_NAMES, STATUS_OK


@dataclass
class HandlingResult:
    """Time histories of one run plus its metrics.

    ``status`` is ``"ok"`` or says why the run failed (spin, rollover, cone hit, ...); ``failed_at_s`` gives
    the time. ``metrics`` holds only finite floats; a metric that cannot be computed is absent and named
    in ``notes``.
    """

    maneuver: str
    vehicle_id: str
    dt_s: float
    states: np.ndarray
    aux: np.ndarray
    inputs: np.ndarray
    steering_wheel_rad: np.ndarray
    steering_ratio: float
    status: str = "ok"
    failed_at_s: float | None = None
    metrics: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_kernel(cls, maneuver, setup, raw, **kw) -> HandlingResult:
        """Wrap the kernel output ``(states, aux, inputs, sw, status, last)``."""
        xs, aux, us, sw, status, last = raw
        res = cls(maneuver, setup.vehicle.id, setup.dt_s, xs[: last + 1], aux[: last + 1], us[: last + 1],
                  sw[: last + 1], setup.steering_ratio, **kw)  # fmt: skip
        if status != STATUS_OK:
            res.fail(STATUS_NAMES[int(status)], last * setup.dt_s)
        return res

    def fail(self, why: str, at_s: float) -> None:
        """Mark the run failed (first failure wins)."""
        if self.status == "ok":
            self.status = why
            self.failed_at_s = float(at_s)

    @property
    def ok(self) -> bool:
        """True when the manoeuvre was completed."""
        return self.status == "ok"

    def set_metric(self, key: str, value: float) -> None:
        """Store a metric only when finite (else a note)."""
        if value is None or not math.isfinite(float(value)):
            self.notes.append(f"{key}: no finite value")
        else:
            self.metrics[key] = float(value)

    @cached_property
    def channels(self) -> dict[str, np.ndarray]:
        """Named time histories in SI units (angles in rad) plus degree/km/h views for reading."""
        x, a = self.states, self.aux
        t = np.arange(x.shape[0]) * self.dt_s
        ch = {
            "time_s": t, "x_m": x[:, S.X], "y_m": x[:, S.Y], "yaw_rad": x[:, S.PSI], "vx_mps": x[:, S.VX],
            "vy_mps": x[:, S.VY], "yaw_rate_radps": x[:, S.R], "roll_rad": x[:, S.ROLL],
            "roll_rate_radps": x[:, S.ROLLD], "pitch_rad": x[:, S.PITCH], "heave_m": x[:, S.Z],
            "lateral_accel_mps2": a[:, A.AY], "longitudinal_accel_mps2": a[:, A.AX], "sideslip_rad": a[:, A.BETA],
            "steering_wheel_rad": self.steering_wheel_rad, "road_wheel_rad": self.steering_wheel_rad / self.steering_ratio,
        }  # fmt: skip
        for i, w in enumerate(WHEELS):
            ch[f"fz_{w}_n"] = a[:, A.FZ + i]
            ch[f"fx_{w}_n"] = a[:, A.FX + i]
            ch[f"fy_{w}_n"] = a[:, A.FY + i]
            ch[f"slip_angle_{w}_rad"] = a[:, A.ALPHA + i]
            ch[f"slip_ratio_{w}"] = a[:, A.KAPPA + i]
            ch[f"camber_{w}_rad"] = a[:, A.GAMMA + i]
            ch[f"wheel_torque_{w}_nm"] = self.inputs[:, 1 + i]
            ch[f"wheel_speed_{w}_radps"] = x[:, S.OMEGA + i]
        return ch

    def to_dataframe(self):
        """All channels as a pandas DataFrame indexed by time."""
        import pandas as pd

        return pd.DataFrame(self.channels).set_index("time_s")

    def summary(self) -> dict:
        """JSON-ready summary: maneuver, vehicle, status, metrics, notes."""
        out = {"maneuver": self.maneuver, "vehicle": self.vehicle_id, "status": self.status,
               "metrics": dict(self.metrics)}  # fmt: skip
        if self.failed_at_s is not None:
            out["failed_at_s"] = self.failed_at_s
        if self.notes:
            out["notes"] = list(self.notes)
        return out

    def plot(self, path: str | None = None):
        """Standard figure (steering, yaw rate, lateral acceleration, roll, path); returns (fig, axes)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        ch = self.channels
        t = ch["time_s"]
        fig, axes = plt.subplots(3, 2, figsize=(11, 8), constrained_layout=True)
        ax = axes.ravel()
        ax[0].plot(t, np.degrees(ch["steering_wheel_rad"]))
        ax[0].set_ylabel("steering wheel / deg")
        ax[1].plot(t, np.degrees(ch["yaw_rate_radps"]))
        ax[1].set_ylabel("yaw rate / deg/s")
        ax[2].plot(t, ch["lateral_accel_mps2"])
        ax[2].set_ylabel("a_y / m/s²")
        ax[3].plot(t, np.degrees(ch["roll_rad"]), label="roll")
        ax[3].plot(t, np.degrees(ch["sideslip_rad"]), label="sideslip")
        ax[3].set_ylabel("angle / deg")
        ax[3].legend()
        ax[4].plot(t, ch["vx_mps"] * 3.6)
        ax[4].set_ylabel("speed / km/h")
        for a_ in ax[:5]:
            a_.set_xlabel("time / s")
        ax[5].plot(ch["x_m"], ch["y_m"], label="vehicle CG")
        for name, (xs, ys) in self.extra.get("overlays", {}).items():
            ax[5].plot(xs, ys, ".", ms=3, label=name)
        ax[5].set_xlabel("x / m")
        ax[5].set_ylabel("y / m")
        ax[5].legend(fontsize=7)
        fig.suptitle(f"{self.maneuver} - {self.vehicle_id} - {self.status}")
        if path:
            fig.savefig(path, dpi=110)
        return fig, axes
