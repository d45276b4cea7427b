"""``evbench ride VEHICLE``, ``evbench ride compare-conversion``, ``evbench ride compare-in-wheel``,
``evbench ride tune-sas``.

``evbench ride VEHICLE ...`` is short for ``evbench ride run VEHICLE ...`` (a group whose default command is
``run``), so the documented form of the issue keeps working next to the comparison subcommands.
"""

from __future__ import annotations

from typing import Annotated

import typer
from typer.core import TyperGroup

from .common import console, fmt, print_json


class _DefaultRunGroup(TyperGroup):
    """A group that runs ``run`` when the first argument is not a subcommand name."""

    def parse_args(self, ctx, args):  # noqa: D102
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


def _save_plot(obj, path: str | None) -> None:
    if not path:
        return
    import matplotlib

    matplotlib.use("Agg")
    fig, _ = obj.plot()
    fig.savefig(path, dpi=120)
    typer.echo(f"plot written to {path}", err=True)


def register(app: typer.Typer) -> None:
    """Add the ``ride`` command group to ``app``."""
    ride_app = typer.Typer(
        cls=_DefaultRunGroup,
        help="Ride and vertical dynamics (7-DOF car, ISO 8608 roads, ISO 2631 comfort, active suspension). "
        "'evbench ride VEHICLE' = 'evbench ride run VEHICLE'.",
        no_args_is_help=True,
    )
    app.add_typer(ride_app, name="ride")

    @ride_app.command("run")
    def run_cmd(
        vehicle: Annotated[str, typer.Argument(help="built-in id, YAML path, or --specs row id")],
        road: Annotated[str, typer.Option(help="iso8608:A..H | sine:A_m:lambda_m | bump:h_m:l_m | pothole:d_m:l_m | csv:PATH")] = "iso8608:C",
        speed: Annotated[float, typer.Option(help="constant speed, km/h (> 0)")] = 80.0,
        suspension: Annotated[str, typer.Option(help="passive | sas | skyhook | groundhook")] = "passive",
        actuator: Annotated[str | None, typer.Option(help="hydraulic | ideal | semi-active (default: hydraulic for sas, semi-active for skyhook/groundhook)")] = None,
        duration: Annotated[float, typer.Option(help="simulated time, s")] = 30.0,
        seed: Annotated[int, typer.Option(help="random-road seed")] = 2631,
        correlation: Annotated[float, typer.Option(help="left/right track coherence 0..1 (random roads)")] = 0.0,
        specs: Annotated[str | None, typer.Option(help="spec sheet the id refers to")] = None,
        json_: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
        plot: Annotated[str | None, typer.Option(help="write a plot of the time histories to this file")] = None,
    ) -> None:  # fmt: skip
        """Run one vehicle over a road at constant speed and print the ride metrics."""
        from ..core.errors import SimulationError
        from ..core.units import KMH_PER_MPS
        from ..maneuvers.ride import RideScenario, ride
        from ..params import load_vehicle

        v = load_vehicle(vehicle, specs=specs)
        s = RideScenario(road=road, speed_mps=speed / KMH_PER_MPS, duration_s=duration, seed=seed,
                         correlation=correlation, suspension=suspension, actuator=actuator)  # fmt: skip
        res = ride(v, s)
        if not res.ok:
            raise SimulationError(f"{v.id}: {res.status}: {res.message}")
        if json_:
            print_json({"metrics": res.metrics, "details": res.details, "comfort_category": res.comfort_category,
                        "vehicle": v.id, "road": road, "speed_kmh": speed, "suspension": suspension,
                        "actuator": s.actuator_mode})  # fmt: skip
        else:
            from rich.table import Table

            t = Table(title=f"ride: {v.id} on {road} at {speed:g} km/h, {suspension} ({s.actuator_mode})")
            t.add_column("metric")
            t.add_column("value", justify="right")
            for k, val in {**res.metrics, **res.details}.items():
                t.add_row(k, fmt(val, 4))
            t.add_row("ISO 2631-1 comfort (seat, Wk)", res.comfort_category)
            console().print(t)
        _save_plot(res, plot)

    @ride_app.command("compare-conversion")
    def conversion_cmd(
        parameter_set: Annotated[str, typer.Option(help="shipped ride parameter set (data/ride/*.yaml)")] = "abubakar2014_ev_conversion",
        actuator: Annotated[str, typer.Option(help="hydraulic | ideal")] = "hydraulic",
        json_: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
        plot: Annotated[str | None, typer.Option(help="write the comparison plot to this file")] = None,
    ) -> None:  # fmt: skip
        """Seed 002: passive 60:40 vs passive 40:60 vs SAS active 40:60 (its Table 4, with the seed's values)."""
        from ..maneuvers.ride import compare_conversion

        cmp_ = compare_conversion(parameter_set, actuator=actuator)
        tab = cmp_.table()
        if json_:
            print_json({"table4": {k: {c: float(r[c]) for c in tab.columns if c != "key"}
                                   for k, (_, r) in zip(tab["key"], tab.iterrows(), strict=True)},
                        "metrics": cmp_.metrics, "costs": cmp_.costs().to_dict()})  # fmt: skip
        else:
            from rich.table import Table

            t = Table(title="RMS responses on the random road (form of seed 002 Table 4); seed values in brackets")
            for c in ("response", "passive 60:40", "passive 40:60", "active 40:60", "improvement over 40:60 %"):
                t.add_column(c, justify="right" if c != "response" else "left")
            for label, r in tab.iterrows():
                t.add_row(label, f"{r.passive_60_40:.4g} [{r.seed_passive_60_40:.4g}]",
                          f"{r.passive_40_60:.4g} [{r.seed_passive_40_60:.4g}]",
                          f"{r.active_40_60:.4g} [{r.seed_active_40_60:.4g}]",
                          f"{r.improvement_pct:.1f} [{r.seed_improvement_pct:.1f}]")  # fmt: skip
            console().print(t)
            console().print(f"mean improvement {cmp_.metrics['improvement_mean_pct']:.1f} % (seed 002: 71.1 %)")
            c = Table(title="what it costs (not in seed 002)")
            c.add_column("quantity")
            for col in cmp_.costs().columns:
                c.add_column(col, justify="right")
            for q, r in cmp_.costs().iterrows():
                c.add_row(q, *(f"{x:.4g}" for x in r))
            console().print(c)
        _save_plot(cmp_, plot)

    @ride_app.command("compare-in-wheel")
    def in_wheel_cmd(
        vehicle: Annotated[str, typer.Argument(help="built-in id, YAML path, or --specs row id")],
        added_mass: Annotated[float | None, typer.Option(help="machine mass moved into each wheel, kg (default: the powertrain layer's in-wheel machine estimate)")] = None,
        amplitude: Annotated[float, typer.Option(help="sine road amplitude, m")] = 0.01,
        wavelength: Annotated[float, typer.Option(help="sine road wavelength, m")] = 0.8,
        speed_min: Annotated[float, typer.Option(help="lowest speed, km/h")] = 2.0,
        speed_max: Annotated[float, typer.Option(help="highest speed, km/h")] = 80.0,
        step: Annotated[float, typer.Option(help="speed step, km/h")] = 2.0,
        specs: Annotated[str | None, typer.Option(help="spec sheet the id refers to")] = None,
        json_: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
        plot: Annotated[str | None, typer.Option(help="write the comparison plot to this file")] = None,
    ) -> None:  # fmt: skip
        """Seed 001: on-board vs in-wheel motors on a sine road, body accel and tyre-load r.m.s. vs speed."""
        import numpy as np

        from ..core.errors import InputError
        from ..core.units import KMH_PER_MPS
        from ..maneuvers.ride import compare_in_wheel
        from ..params import load_vehicle

        if not (0 < speed_min < speed_max and step > 0):
            raise InputError("need 0 < speed-min < speed-max and step > 0 (km/h)", field="--speed-min/--speed-max")
        v = load_vehicle(vehicle, specs=specs)
        speeds = np.arange(speed_min, speed_max + 0.5 * step, step) / KMH_PER_MPS
        cmp_ = compare_in_wheel(v, speeds, added_mass, amplitude, wavelength)
        df = cmp_.to_dataframe()
        if json_:
            print_json({"metrics": cmp_.metrics, "added_mass_source": cmp_.added_mass_source,
                        "rows": df.to_dict(orient="records")})  # fmt: skip
        else:
            from rich.table import Table

            t = Table(title=f"{v.id}: on-board vs in-wheel (+{cmp_.added_unsprung_mass_kg:g} kg/wheel), sine road "
                      f"A = {amplitude} m, lambda = {wavelength} m")  # fmt: skip
            for c in ("km/h", "Hz", "body a rms OB", "body a rms IW", "increase %", "Fz ratio f OB", "Fz ratio f IW",
                      "Fz ratio r OB", "Fz ratio r IW"):  # fmt: skip
                t.add_column(c, justify="right")
            for _, r in df.iterrows():
                t.add_row(fmt(r.speed_kmh, 0), fmt(r.frequency_hz, 1), fmt(r.body_accel_rms_mps2_on_board, 3),
                          fmt(r.body_accel_rms_mps2_in_wheel, 3), fmt(r.body_accel_increase_pct, 1),
                          fmt(r.tire_load_ratio_front_on_board, 3), fmt(r.tire_load_ratio_front_in_wheel, 3),
                          fmt(r.tire_load_ratio_rear_on_board, 3), fmt(r.tire_load_ratio_rear_in_wheel, 3))  # fmt: skip
            console().print(t)
            console().print(
                f"added unsprung mass per wheel: {cmp_.added_unsprung_mass_kg:.1f} kg ({cmp_.added_mass_source})"
            )
            m = cmp_.metrics
            console().print(f"peak body accel r.m.s.: on-board {m['body_accel_rms_peak_on_board_mps2']:.3f}, in-wheel "
                            f"{m['body_accel_rms_peak_in_wheel_mps2']:.3f} m/s^2 ({m['body_accel_peak_increase_pct']:+.1f} %;"
                            f" seed 001: up to +56 %)")  # fmt: skip
        _save_plot(cmp_, plot)

    @ride_app.command("tune-sas")
    def tune_cmd(
        parameter_set: Annotated[str, typer.Option(help="shipped ride parameter set (data/ride/*.yaml)")] = "abubakar2014_ev_conversion",
        duration: Annotated[float, typer.Option(help="simulated time per run, s")] = 10.0,
        json_: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
        plot: Annotated[str | None, typer.Option(help="write the tuning maps to this file")] = None,
    ) -> None:  # fmt: skip
        """Seed 002 §3.2 systematic SAS tuning on the 40:60 car: K x B grid (42 runs), then C_d, then P."""
        from dataclasses import replace

        from ..maneuvers.ride import actuator_of_set, conversion_scenario, tune_sas
        from ..maneuvers.ride import parameter_set as pset

        d_after = (40, 60)
        s = replace(conversion_scenario(parameter_set), duration_s=duration)
        tun = tune_sas(pset(parameter_set, d_after), s, actuator=actuator_of_set(parameter_set))
        if json_:
            print_json({"metrics": tun.metrics, "outer_crms": tun.outer.to_numpy().tolist(), "failed": tun.failed})
        else:
            console().print("CRMS (mean active/passive r.m.s. ratio) of the outer loop, rows K, columns B:")
            console().print(tun.outer.to_string(float_format=lambda x: f"{x:.3f}"))
            console().print(f"chosen: {tun.metrics}")
            if tun.failed:
                console().print(f"failed runs ({len(tun.failed)}): {', '.join(tun.failed[:8])}")
        _save_plot(tun, plot)

    @ride_app.command("modes")
    def modes_cmd(
        vehicle: Annotated[str, typer.Argument(help="built-in id, YAML path, or --specs row id")],
        specs: Annotated[str | None, typer.Option(help="spec sheet the id refers to")] = None,
        speed: Annotated[float | None, typer.Option(help="km/h: delay the rear input by wheelbase/speed in the plot")] = None,
        json_: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
        plot: Annotated[str | None, typer.Option(help="write the frequency responses (transmissibility) to this file")] = None,
    ) -> None:  # fmt: skip
        """Natural modes of the linear 7-DOF model, quarter-car frequencies per axle, transmissibility."""
        from ..core.units import KMH_PER_MPS
        from ..maneuvers.ride import frequency_response, full_car_from_vehicle
        from ..models import ride as rm
        from ..params import load_vehicle

        v = load_vehicle(vehicle, specs=specs)
        p = full_car_from_vehicle(v)
        modes = rm.natural_modes(p)
        bounce, hop = rm.body_bounce_and_wheel_hop_hz(p)
        axles = {}
        for name, corner in (("front", rm.FL), ("rear", rm.RL)):
            qc = p.quarter_car(corner)
            f1, f2 = rm.quarter_car_natural_frequencies_hz(qc)
            axles[name] = {"body_hz": f1, "wheel_hop_hz": f2}
        fr = frequency_response(p, speed_mps=None if speed is None else speed / KMH_PER_MPS)
        _save_plot(fr, plot)
        if json_:
            print_json({"body_bounce_hz": bounce, "wheel_hop_hz": hop, "quarter_car": axles,
                        "modes": [m.__dict__ for m in modes], "frequency_response": fr.metrics})  # fmt: skip
            return
        from rich.table import Table

        t = Table(title=f"{v.id}: undamped modes of the 7-DOF model")
        for c in ("Hz", "dominant", "body energy share", "heave share"):
            t.add_column(c, justify="right")
        for m in modes:
            t.add_row(fmt(m.frequency_hz, 2), m.dominant, fmt(m.body_share, 3), fmt(m.heave_share, 3))
        console().print(t)
        console().print(f"body bounce {bounce:.2f} Hz, wheel hop {hop:.2f} Hz; quarter cars: "
                        + ", ".join(f"{k} {a['body_hz']:.2f} / {a['wheel_hop_hz']:.2f} Hz" for k, a in axles.items()))  # fmt: skip
