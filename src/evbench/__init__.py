"""evbench: evaluate battery electric vehicle concepts from a few public parameters.

Stable Python API (used by scripts): :func:`load_vehicle`, :func:`read_spec_sheet`, :func:`load_cycle`,
:func:`drive`. Importing evbench has no side effects; heavy modules load on first use.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from .core.version import __version__ as __version__

_LAZY = {
    "load_vehicle": "evbench.params",
    "read_spec_sheet": "evbench.params",
    "builtin_vehicles": "evbench.params",
    "Vehicle": "evbench.params",
    "load_cycle": "evbench.maneuvers.cycles",
    "Cycle": "evbench.maneuvers.cycles",
    "drive": "evbench.maneuvers.drive",
    "DriveResult": "evbench.maneuvers.drive",
    "evaluate_vehicle": "evbench.evaluate.evaluation",
    "iso2631_weighting": "evbench.components.iso2631",
    "iso8608_road": "evbench.components.road",
    "load_tire": "evbench.components.tire",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'evbench' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])


__all__ = list(_LAZY)
