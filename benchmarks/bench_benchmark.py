"""Engineering score (Rosenberger et al., §5): `evbench benchmark` on the 9 built-in vehicles should finish
in about a minute including the parameter-swap explanations and the HTML report."""

from __future__ import annotations

import tempfile

from harness import Case


def cases() -> list[Case]:
    import evbench
    from evbench.evaluate.benchmark import load_definition, run_benchmark
    from evbench.report.benchmark_report import render_html, write_report

    fleet = list(evbench.builtin_vehicles().values())
    definition = load_definition()
    result = run_benchmark(fleet, definition)
    out = tempfile.mkdtemp(prefix="evbench_bench_")

    def full():
        write_report(run_benchmark(fleet, definition), out)

    return [
        Case(
            "score+rank 9 vehicles (simulation, no explanations)",
            lambda: run_benchmark(fleet, definition, explain=False),
            None,
            5,
        ),
        Case("benchmark 9 vehicles with explanations", lambda: run_benchmark(fleet, definition), None, 5),
        Case("render HTML report (9 vehicles)", lambda: render_html(result), None, 3),
        Case("benchmark + explanations + HTML report", full, 60.0, 3, "target: about a minute"),
    ]
