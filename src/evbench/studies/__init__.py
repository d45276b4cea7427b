"""Design studies at scale: design spaces, sweeps, sensitivity, multi-objective optimisation, executors
(serial, local processes, Dask distributed) and a resumable SQLite result store. See ``docs/studies.md``.

Python API::

    from evbench.studies import load_study, run_study
    result = run_study(load_study("examples/powertrain_study.yaml"), executor="local", db="id3.db")
    result.to_dataframe(); result.metrics; result.plot("pareto")
"""

from __future__ import annotations

from ..core.lazy import lazy_attributes

_LAZY = {
    "Study": "evbench.studies.space",
    "load_study": "evbench.studies.space",
    "study_from_dict": "evbench.studies.space",
    "run_study": "evbench.studies.runner",
    "open_session": "evbench.studies.runner",
    "RunOptions": "evbench.studies.runner",
    "StudyResult": "evbench.studies.results",
    "ResultStore": "evbench.studies.store",
    "PointStatus": "evbench.studies.store",
    "make_executor": "evbench.studies.executors",
    "derive_vehicle": "evbench.studies.derive",
}


__getattr__, __dir__ = lazy_attributes(globals(), _LAZY)

__all__ = list(_LAZY)
