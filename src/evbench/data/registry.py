"""Registry of shipped data files: paths, names and provenance lines (``provenance.yaml``)."""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

from ..core.yaml_io import read_yaml

_ROOT = Path(str(resources.files("evbench.data")))


def data_path(relative: str) -> Path:
    """Absolute path of a shipped data file, e.g. ``data_path("cycles/udds.csv")``."""
    return _ROOT / relative


@cache
def provenance() -> dict[str, str]:
    """Provenance line of every shipped data file (relative path -> text)."""
    return dict(read_yaml(_ROOT / "provenance.yaml", expect=dict))


def provenance_of(relative: str) -> str:
    """Provenance line of one shipped file ('' if none is recorded)."""
    return provenance().get(relative, "")


def names(folder: str, suffix: str) -> list[str]:
    """Stems of the shipped files in ``folder`` with ``suffix`` (sorted)."""
    return sorted(p.stem for p in (_ROOT / folder).glob(f"*{suffix}"))
