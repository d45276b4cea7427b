"""Powertrain benchmarks: dq map build, scaled map build, WLTC in ECM vs simple mode, charging."""

from __future__ import annotations

import math
import statistics
import time

from harness import Case


def _median_time(fn, repeats: int = 15) -> float:
    for _ in range(3):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def cases() -> list[Case]:
    """Targets: 100x100 dq map <= 50 ms; WLTC in ECM mode <= 5x the simple mode."""
    import evbench
    from evbench.components.machine.ipm import ipm_from_rating, ipm_map
    from evbench.components.machine.scaled import scale_reference
    from evbench.maneuvers.charging import charge_ecm, charge_seed
    from evbench.maneuvers.drive import drive
    from evbench.models.longitudinal import LongitudinalSettings

    w_max = 16000 * math.pi / 30
    params = ipm_from_rating(420.0, 240e3, w_max, 360.0)
    vehicle = evbench.load_vehicle("tesla_m3_srp_2021")
    simple = LongitudinalSettings(battery_mode="simple", record=False)
    ecm = LongitudinalSettings(battery_mode="ecm", record=False)
    t_simple = _median_time(lambda: drive(vehicle, "wltc_class3b", simple))
    return [
        Case(
            "IPM dq map 100x100 (envelope + losses)",
            lambda: ipm_map(params, w_max, 100, 100, power_limit_w=240e3),
            target_s=0.050,
        ),
        Case("scaled reference map 61x81", lambda: scale_reference("PMSM", 420.0, 240e3, w_max).machine_map()),
        Case("WLTC 3b drive, simple battery", lambda: drive(vehicle, "wltc_class3b", simple), repeats=9),
        Case(
            "WLTC 3b drive, ECM battery",
            lambda: drive(vehicle, "wltc_class3b", ecm),
            target_s=5.0 * t_simple,
            repeats=9,
            note=f"target = 5 x simple ({t_simple * 1e3:.2f} ms)",
        ),
        Case("charge 10-80 %, Rosenberger et al. eq. 2", lambda: charge_seed(vehicle)),
        Case("charge 10-80 % pack-ECM CC-CV (1 s steps)", lambda: charge_ecm(vehicle)),
    ]
