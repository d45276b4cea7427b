"""Matplotlib plots of results (imported lazily by the results' ``plot()``; Agg backend)."""

from __future__ import annotations

import numpy as np


def _figure(nrows: int = 1, ncols: int = 1, figsize=(8, 5), sharex: bool = False):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, ncols, figsize=figsize, sharex=sharex, squeeze=False)
    return fig, axes


def plot_drive(result, axes=None):
    """Speed (cycle vs driven), battery power and SOC over time; returns (fig, axes)."""
    if axes is None:
        fig, ax = _figure(3, 1, figsize=(9, 7), sharex=True)
        axes = ax[:, 0]
    else:
        fig = axes[0].figure
    t = result.cycle.time_s
    ch = result.channels
    axes[0].plot(t, result.cycle.speed_mps * 3.6, color="0.6", lw=2, label="cycle")
    if ch:
        axes[0].plot(t, ch["speed_mps"] * 3.6, color="C0", lw=1, label="vehicle")
        # per-step values (the mean over the step ending at t): drawn as steps
        axes[1].plot(t, ch["battery_power_w"] / 1e3, color="C1", lw=0.8, drawstyle="steps-pre")
        axes[2].plot(t, ch["soc"] * 100, color="C2")
    axes[0].set_ylabel("speed [km/h]")
    axes[0].legend(loc="upper left")
    axes[1].set_ylabel("battery power [kW]")
    axes[2].set_ylabel("SOC [%]")
    axes[2].set_xlabel("time [s]")
    axes[0].set_title(
        f"{result.vehicle_id} on {result.cycle.name}: {result.consumption_battery_kwh_100km:.1f} kWh/100km (battery), "
        f"{result.consumption_grid_kwh_100km:.1f} (grid)"
    )
    fig.tight_layout()
    return fig, axes


def plot_accel(result, ax=None):
    """Speed over time of the full-power run; returns (fig, ax)."""
    if ax is None:
        fig, a = _figure()
        ax = a[0, 0]
    else:
        fig = ax.figure
    ax.plot(result.time_s, result.speed_mps * 3.6)
    ax.axhline(100, color="0.6", ls="--")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [km/h]")
    ax.set_title(
        f"{result.vehicle_id}: 0-100 km/h in {result.accel_0_100_s:.2f} s, top {result.top_speed_kmh:.0f} km/h"
    )
    fig.tight_layout()
    return fig, ax


def plot_machine_map(machine_map, ax=None, title: str = ""):
    """Motoring efficiency contours within the torque envelope; returns (fig, ax)."""
    if ax is None:
        fig, a = _figure()
        ax = a[0, 0]
    else:
        fig = ax.figure
    s, t, eta = machine_map.efficiency_grid(120, 100)
    rpm = s * 60 / (2 * np.pi)
    levels = [0.70, 0.80, 0.85, 0.88, 0.90, 0.92, 0.94, 0.95, 0.96, 0.97, 0.98]
    cs = ax.contourf(rpm, t, eta.T, levels=levels, cmap="viridis", extend="both")
    fig.colorbar(cs, ax=ax, label="efficiency")
    ax.plot(machine_map.speed_radps * 60 / (2 * np.pi), machine_map.max_torque_nm, color="k", lw=2)
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("torque [N m]")
    ax.set_title(title or machine_map.source)
    fig.tight_layout()
    return fig, ax
