"""Study results: the rows of the store as a DataFrame, feasibility, Pareto front, plots."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..core.errors import InputError
from .space import Study
from .store import ResultStore


def feasible(row: dict[str, Any], study: Study) -> bool:
    """A completed row that satisfies every constraint."""
    if row["status"] != "completed":
        return False
    m = row["metrics"]
    return all(c.metric in m and c.violation(m[c.metric]) <= 0.0 for c in study.constraints)


def pareto_rows(rows: Sequence[dict[str, Any]], study: Study) -> list[dict[str, Any]]:
    """Non-dominated feasible rows for the study's objectives (minimisation form)."""
    cand = [r for r in rows if feasible(r, study) and all(o.metric in r["metrics"] for o in study.objectives)]
    if not cand:
        return []
    import numpy as np

    vals = np.array([[o.minimised(r["metrics"][o.metric]) for o in study.objectives] for r in cand], dtype=float)
    front = []
    for i in range(len(cand)):
        le = np.all(vals <= vals[i], axis=1)
        lt = np.any(vals < vals[i], axis=1)
        if not np.any(le & lt):
            front.append(cand[i])
    return front


@dataclass
class StudyResult:
    """Rows of a study's result store with its definition; ``metrics`` summarises the run."""

    db: Path
    study: Study | None
    rows: list[dict[str, Any]]
    analysis: dict[str, Any]
    stats: Any = None

    @classmethod
    def from_db(cls, db: str | Path, study: Study | None = None, stats: Any = None) -> StudyResult:
        """Read a result database (the study definition is taken from it when not given)."""
        with ResultStore(db, readonly=True) as s:
            if study is None:
                data = s.get_meta("study")
                study = Study.model_validate(data) if data else None
            rows = list(s.rows())
            analysis = {k: s.get_analysis(k) for k in ("pareto", "sensitivity", "optimization")}
        return cls(Path(db), study, rows, {k: v for k, v in analysis.items() if v is not None}, stats)

    @property
    def metrics(self) -> dict[str, float]:
        """Counts and best objective values (floats, never NaN)."""
        done = [r for r in self.rows if r["status"] == "completed"]
        out = {
            "n_evaluations": float(len(self.rows)),
            "n_completed": float(len(done)),
            "n_failed": float(len(self.rows) - len(done)),
        }
        if self.study:
            ok = [r for r in done if feasible(r, self.study)]
            out["n_feasible"] = float(len(ok))
            out["n_pareto"] = float(len(pareto_rows(done, self.study)))
            for o in self.study.objectives:
                vals = [r["metrics"][o.metric] for r in ok if o.metric in r["metrics"]]
                if vals:
                    out[f"best_{o.metric}"] = float(min(vals) if o.sense == "min" else max(vals))
        if self.stats is not None and self.stats.wall_s > 0:
            out["evaluations_per_s"] = float(self.stats.rate_per_s)
        return {k: v for k, v in out.items() if math.isfinite(v)}

    def to_dataframe(self):
        """One row per evaluation: ``point_id``, ``status``, inputs, metrics, ``error``, ``elapsed_s``."""
        import pandas as pd

        recs = []
        for r in self.rows:
            rec = {"point_id": r["point_id"], "status": r["status"], **r["inputs"], **r["metrics"]}
            rec.update(error=r["error"], elapsed_s=r["elapsed_s"], worker=r["worker"])
            recs.append(rec)
        return pd.DataFrame.from_records(recs)

    def pareto(self) -> list[dict[str, Any]]:
        """Non-dominated feasible rows."""
        if not self.study:
            return []
        return pareto_rows([r for r in self.rows if r["status"] == "completed"], self.study)

    def plot(self, kind: str = "pareto"):
        """``pareto`` (first two objectives, front highlighted), ``parallel`` (coordinates), ``sensitivity``.

        Returns ``(fig, axes)``.
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        if kind == "pareto":
            return self._plot_pareto(plt)
        if kind == "parallel":
            return self._plot_parallel(plt)
        if kind == "sensitivity":
            return self._plot_sensitivity(plt)
        raise InputError(f"unknown plot {kind!r}; accepted: pareto, parallel, sensitivity", field="--kind")

    def _objectives(self) -> list:
        if not self.study or len(self.study.objectives) < 1:
            raise InputError("the study has no objectives to plot", field="objectives")
        return list(self.study.objectives)

    def _plot_pareto(self, plt):
        objs = self._objectives()
        if len(objs) < 2:
            raise InputError("a Pareto plot needs two objectives", field="objectives")
        x, y = objs[0].metric, objs[1].metric
        done = [r for r in self.rows if r["status"] == "completed" and x in r["metrics"] and y in r["metrics"]]
        fig, ax = plt.subplots(figsize=(6.5, 4.8))
        feas = [r for r in done if feasible(r, self.study)]
        infeas = [r for r in done if not feasible(r, self.study)]
        ax.scatter([r["metrics"][x] for r in infeas], [r["metrics"][y] for r in infeas], s=10, c="0.8",
                   label="infeasible")  # fmt: skip
        colour_key = "topology" if any("topology" in r["inputs"] for r in feas) else None
        if colour_key:
            for cat in sorted({str(r["inputs"].get(colour_key)) for r in feas}):
                sel = [r for r in feas if str(r["inputs"].get(colour_key)) == cat]
                ax.scatter([r["metrics"][x] for r in sel], [r["metrics"][y] for r in sel], s=14, alpha=0.7, label=cat)
        else:
            ax.scatter([r["metrics"][x] for r in feas], [r["metrics"][y] for r in feas], s=14, alpha=0.7,
                       label="feasible")  # fmt: skip
        full = self.pareto()
        if len(objs) > 2:
            ax.scatter([r["metrics"][x] for r in full], [r["metrics"][y] for r in full], s=40, facecolors="none",
                       edgecolors="k", lw=0.8, label=f"Pareto front, all {len(objs)} objectives ({len(full)})")  # fmt: skip
        pair = self.study.model_copy(update={"objectives": (objs[0], objs[1])})
        front = sorted(pareto_rows(done, pair), key=lambda r: r["metrics"][x])
        ax.plot([r["metrics"][x] for r in front], [r["metrics"][y] for r in front], "k.-", lw=1.2, ms=7,
                drawstyle="steps-post" if objs[0].sense == objs[1].sense else "default",
                label=f"Pareto front of {x} / {y} ({len(front)})")  # fmt: skip
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.set_title(f"{self.study.name}: {len(done)} evaluations")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        return fig, ax

    def _plot_parallel(self, plt):
        import numpy as np

        study = self.study
        if study is None:
            raise InputError("no study definition in the database", field="--db")
        done = [r for r in self.rows if r["status"] == "completed"]
        cols: list[tuple[str, list]] = []
        for v in study.variables:
            vals = [r["inputs"].get(v.name) for r in done]
            if v.kind == "categorical":
                vals = [v.choices.index(x) if x in v.choices else math.nan for x in vals]
            cols.append((v.name, vals))
        for o in study.objectives:
            cols.append((o.metric, [r["metrics"].get(o.metric, math.nan) for r in done]))
        data = np.array([c[1] for c in cols], dtype=float)
        lo, hi = np.nanmin(data, axis=1, keepdims=True), np.nanmax(data, axis=1, keepdims=True)
        norm = (data - lo) / np.where(hi > lo, hi - lo, 1.0)
        fig, ax = plt.subplots(figsize=(max(6.0, 1.3 * len(cols)), 4.5))
        front = {r["point_id"] for r in self.pareto()}
        for j, r in enumerate(done):
            on = r["point_id"] in front
            ax.plot(range(len(cols)), norm[:, j], color="C3" if on else "0.6", alpha=0.9 if on else 0.15,
                    lw=1.4 if on else 0.6, zorder=3 if on else 1)  # fmt: skip
        ax.set_xticks(range(len(cols)))
        ax.set_xticklabels([c[0] for c in cols], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("normalised (min..max)")
        ax.set_title(f"{study.name}: parallel coordinates (red: Pareto front)")
        fig.tight_layout()
        return fig, ax

    def _plot_sensitivity(self, plt):
        sens = self.analysis.get("sensitivity")
        if not sens:
            raise InputError("no sensitivity analysis in this database (run a method: sensitivity study)",
                             field="--kind")  # fmt: skip
        outputs = list(sens["indices"])
        fig, axes = plt.subplots(1, len(outputs), figsize=(5.0 * len(outputs), 4.0), squeeze=False)
        for ax, out in zip(axes[0], outputs, strict=True):
            ind = sens["indices"][out]
            names = ind["names"]
            keys = ("S1", "ST") if sens["analysis"] == "sobol" else ("mu_star", "sigma")
            w = 0.4
            for k, key in enumerate(keys):
                ax.bar([i + (k - 0.5) * w for i in range(len(names))], ind[key], w, label=key,
                       yerr=ind.get(key + "_conf"), capsize=2)  # fmt: skip
            ax.set_xticks(range(len(names)))
            ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
            ax.set_title(out, fontsize=9)
            ax.legend(fontsize=8)
            ax.grid(axis="y", alpha=0.3)
        fig.suptitle(f"{sens['analysis']} sensitivity")
        fig.tight_layout()
        return fig, axes
