"""What the CPU time of the handling searches is made of: the runs of one slalom search, the parts of a step.

``python benchmarks/handling_cost.py [CAR]`` (default: the Model 3 of the benchmark table) runs the handling
provider's 18 m slalom search (``SLALOM_SEARCH``) once to compile the kernels and plan the driver's lines,
then again, logging every kernel run: its speed, whether its cone watch could end it at a decided strike
(an attempt that another attempt follows), the steps simulated, the steps of the whole run and its CPU
time. Then it times the parts of a kernel step on the states of one whole run at 60 km/h:

- the closed-loop step (``simulate``: driver, drive torques, stability control, RK4 step, checks);
- the model's RK4 step alone (four calls of the double-track derivative);
- the 16 Magic Formula evaluations of that step (4 wheels x 4 stages, at the run's recorded slips);
- the same RK4 step with linear tyres (the model without the Magic Formula);
- the optimal preview driver (two predictions of 24 Euler steps of the single-track model), and the same
  without the saturation of its model's axle forces (the share of its ``tanh`` calls).

CPU time (``time.process_time``), the least of 5 repeats: the machine may be shared. Nothing is changed or
fitted; not part of the tests. The README's "What limits the missed figures" quotes the figures.
"""

from __future__ import annotations

import argparse
import math
import time
from contextlib import contextmanager

import numpy as np
from numba import njit

import evbench
from evbench.components.tire.kernel import LINEAR, AxleTyre, SimpleTireParams, TyrePack, placeholder_params, tire_forces
from evbench.control.driver import limit_front_slip, steer_actuate
from evbench.control.preview_driver import optimal_preview_steer
from evbench.core.units import KMH_PER_MPS
from evbench.evaluate.providers.handling import SLALOM_SEARCH
from evbench.maneuvers.handling import Slalom, course, setup_for
from evbench.maneuvers.handling.simulate import STATUS_DECIDED
from evbench.models.double_track import (
    A_ALPHA,
    A_FZ,
    A_GAMMA,
    A_KAPPA,
    A_N,
    S_PSI,
    S_R,
    S_VX,
    S_VY,
    S_X,
    S_Y,
    rk4_step,
    rk4_workspace,
)


@contextmanager
def logged_runs(log: list):
    """Every kernel run of the cone courses inside the block appended to ``log``: (speed km/h, watched,
    steps simulated, steps of the whole run, stop code, CPU s, raw kernel output, the call's arguments)."""
    inner = course.run

    def run(*args, **kw):
        t0 = time.process_time()
        raw = inner(*args, **kw)
        cpu = time.process_time() - t0
        watched = kw.get("watch") is not None
        log.append(
            (args[4] * KMH_PER_MPS, watched, int(raw[5]), raw[0].shape[0] - 1, int(raw[4]), cpu, raw, (args, kw))
        )
        return raw

    course.run = run
    try:
        yield log
    finally:
        course.run = inner


@njit
def _model_steps(xs, us, dt_s, p, tyres, n):
    w, aux, x = rk4_workspace(), np.zeros(A_N), np.empty(xs.shape[1])
    acc = 0.0
    for k in range(n):
        x[:] = xs[k]
        rk4_step(x, us[k], dt_s, p, tyres, aux, w)
        acc += x[0]
    return acc


@njit
def _tyre_evaluations(aux, tyres, n):
    acc = 0.0
    for k in range(n):
        for _stage in range(4):
            for i in range(4):
                t = tyres.front if i < 2 else tyres.rear
                f = tire_forces(
                    t, aux[k, A_FZ + i], aux[k, A_KAPPA + i], aux[k, A_ALPHA + i], aux[k, A_GAMMA + i], 20.0,
                    i % 2 == 1, tyres.with_mz,
                )  # fmt: skip
                acc += f[0] + f[1] + f[2]
    return acc


@njit
def _driver_steps(xs, sw, path, drv, ratio, dt_s, n):
    work, idx, acc = np.zeros(6), 0, 0.0
    for k in range(n):
        x = xs[k]
        cmd, idx = optimal_preview_steer(
            x[S_X], x[S_Y], x[S_PSI], x[S_VX], x[S_VY], x[S_R], sw[k] / ratio, path, idx, drv, work
        )
        cmd = limit_front_slip(cmd, x[S_VX], x[S_VY], x[S_R], drv)
        acc += steer_actuate(sw[k], cmd * ratio, dt_s, drv)
    return acc


def _cpu_s(fn, repeats: int = 5) -> float:
    fn()  # compiled, warm
    best = math.inf
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def search_runs(setup) -> None:
    """Print the runs of one provider slalom search (its lines planned by a first search)."""
    Slalom().max_speed(setup, **SLALOM_SEARCH)
    with logged_runs([]) as log:
        t0 = time.process_time()
        best, _res, runs = Slalom().max_speed(setup, **SLALOM_SEARCH)
        total = time.process_time() - t0
    print(f"slalom search: {best:.2f} km/h, {runs} runs, {total:.2f} s CPU")
    print("  km/h  watch  steps / whole run  stop  CPU s")
    for v, watched, last, whole, code, cpu, _raw, _call in log:
        print(f"{v:6.2f}  {'yes' if watched else 'no':5s}  {last:6d} / {whole:6d}  {code:4d}  {cpu:.3f}")
    steps = sum(r[2] for r in log)
    stopped = sum(r[2] for r in log if r[4] == STATUS_DECIDED)
    kernel = sum(r[5] for r in log)
    print(
        f"kernel runs {len(log)}, {steps} steps ({stopped} in runs ended at a decided strike), kernel CPU "
        f"{kernel:.2f} s = {kernel / total:.0%} of the search, {kernel / steps * 1e6:.2f} us a step"
    )


def step_parts(setup) -> None:
    """Print the CPU time of the parts of a kernel step on one whole run at 60 km/h."""
    with logged_runs([]) as log:
        Slalom(speed_kmh=60.0).run(setup)
    _v, _w, n, _whole, _code, _cpu, raw, (args, kw) = log[-1]  # the reported attempt: a whole run
    xs, aux, us, sw = raw[0], raw[1], raw[2], raw[3]
    driven, steer_path = args[0], args[2].path  # the setup with the test driver, the driver's path
    dt, p, tyres = float(setup.dt_s), setup.params, setup.tyre_pack
    c, _s = placeholder_params()
    linear = AxleTyre(LINEAR, c, SimpleTireParams(10.0, 10.0, 0.0, 0.0, 1.0, 0.02, 0.5))
    drv, ratio = driven.driver, float(driven.steering_ratio)
    linear_drv = drv._replace(model_fyf_max_n=math.inf, model_fyr_max_n=math.inf)
    parts = {
        "closed-loop step (simulate)": _cpu_s(lambda: course.run(*args, **kw)),
        "RK4 step of the model": _cpu_s(lambda: _model_steps(xs, us, dt, p, tyres, n)),
        "16 Magic Formula evaluations": _cpu_s(lambda: _tyre_evaluations(aux, tyres, n)),
        "RK4 step, linear tyres": _cpu_s(lambda: _model_steps(xs, us, dt, p, TyrePack(linear, linear, True), n)),
        "preview driver": _cpu_s(lambda: _driver_steps(xs, sw, steer_path, drv, ratio, dt, n)),
        "preview driver, no tanh": _cpu_s(lambda: _driver_steps(xs, sw, steer_path, linear_drv, ratio, dt, n)),
    }
    print(f"parts of a step ({n} steps, 60 km/h):")
    for name, cpu in parts.items():
        print(f"  {name:32s} {cpu / n * 1e6:6.2f} us")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("car", nargs="?", default="tesla_m3_srp_2021")
    setup = setup_for(evbench.load_vehicle(ap.parse_args().car))
    search_runs(setup)
    step_parts(setup)


if __name__ == "__main__":
    main()
