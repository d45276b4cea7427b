"""Run the benchmarks and print a table: ``python benchmarks/run.py [name ...]``.

``name`` selects ``benchmarks/bench_<name>.py`` files; without names all are run.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))

from harness import run_case  # noqa: E402


def _fmt(s: float | None) -> str:
    if s is None:
        return "-"
    if s < 1e-3:
        return f"{s * 1e6:.1f} µs"
    return f"{s * 1e3:.2f} ms" if s < 1 else f"{s:.2f} s"


def main(argv: list[str]) -> int:
    files = sorted(HERE.glob("bench_*.py"))
    if argv:
        files = [f for f in files if f.stem.removeprefix("bench_") in argv]
    rows = []
    for f in files:
        spec = importlib.util.spec_from_file_location(f.stem, f)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        for case in mod.cases():
            r = run_case(case)
            r["file"] = f.stem.removeprefix("bench_")
            rows.append(r)
            print(f"  ran {r['file']}: {r['name']}", file=sys.stderr)
    w = max([len(r["name"]) for r in rows] + [10])
    print(f"{'area':<14} {'benchmark':<{w}} {'median':>12} {'min':>12} {'target':>12}  meets")
    for r in rows:
        meets = "-" if r["meets"] is None else ("yes" if r["meets"] else "NO")
        print(
            f"{r['file']:<14} {r['name']:<{w}} {_fmt(r['median_s']):>12} {_fmt(r['min_s']):>12} "
            f"{_fmt(r['target_s']):>12}  {meets}{('  ' + r['note']) if r['note'] else ''}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
