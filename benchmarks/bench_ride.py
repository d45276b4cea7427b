"""Ride targets: 60 s of 7-DOF on an ISO 8608 class C road at 1 kHz <= 50 ms; SAS tuning grid of 42 runs <= 5 s.

Run with ``python benchmarks/run.py ride``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from harness import Case


def cases() -> list[Case]:
    import evbench
    from evbench.concepts.in_wheel_ride import compare_in_wheel
    from evbench.evaluate.providers.ride import ride_metrics
    from evbench.maneuvers import ride as R

    v = evbench.load_vehicle("tesla_m3_srp_2021")
    p = R.FullCarParams.from_vehicle(v)
    s60 = R.RideScenario(road="iso8608:C", duration_s=60.0, dt_s=1e-3)
    s60_lin = replace(s60, asymmetric_dampers=False, tire_liftoff=False, solver="exact")
    road = R.road_input(p, s60)
    ctl, mode = R.controller(p, s60)

    def kernel_only():
        R.simulate(p, s60, road, ctl, mode)

    conv = "abubakar2014_ev_conversion"
    p40 = R.parameter_set(conv, (40, 60))
    s_tune = replace(R.conversion_scenario(conv), duration_s=10.0, suspension="sas")
    passive = R.ride(p40, replace(s_tune, suspension="passive")).metrics
    act_seed = R.actuator_of_set(conv)
    speeds = np.arange(2.0, 81.0, 2.0) / 3.6

    return [
        Case("7-DOF 60 s class C 1 kHz, kernel (passive, nonlinear dampers+lift-off)", kernel_only, 0.050, 7),
        Case("7-DOF 60 s class C 1 kHz, ride() incl. road synthesis", lambda: R.ride(p, s60), 0.050, 7),
        Case("7-DOF linear 60 s class C 1 kHz, exact discretisation (ride())", lambda: R.ride(p, s60_lin), 0.050, 7),
        Case("7-DOF 60 s, SAS + hydraulic actuator", lambda: R.ride(p, replace(s60, suspension="sas")), None, 5),
        Case(
            "SAS tuning grid 42 runs (Table 1, 10 s each, hydraulic)",
            lambda: R.sas_outer_grid(p40, s_tune, passive, actuator=act_seed),
            5.0,
            3,
        ),
        Case("evaluate provider 'ride' (one vehicle)", lambda: ride_metrics(v), 1.0, 5, "target: <= 1 s per vehicle"),
        Case("in-wheel vs on-board, 40 speeds (frequency response)", lambda: compare_in_wheel(v, speeds), None, 5),
    ]
