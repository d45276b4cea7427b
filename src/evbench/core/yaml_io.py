"""The one YAML reader of evbench.

Every YAML file (vehicles, studies, manoeuvres, benchmark definitions, shipped data sets) is read here,
so that a missing file or bad YAML always gives the same one-line :class:`~evbench.core.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .errors import InputError


def read_yaml(path: str | Path, *, expect: type | None = None, source: str | None = None) -> Any:
    """Parse the YAML file ``path``.

    ``expect`` (e.g. ``dict``) checks the type of the top-level value; an empty file gives ``expect()``.
    A missing file, bad YAML or a wrong top-level type raises a one-line :class:`InputError` naming
    ``source`` (default: the path) and, for bad YAML, the line.
    """
    p = Path(path)
    name = source or str(path)
    if not p.is_file():
        raise InputError("file not found", source=name)
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise InputError(f"not valid YAML{where}", source=name) from None
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", source=name) from None
    if expect is not None:
        if data is None:
            return expect()
        if not isinstance(data, expect):
            raise InputError(f"top level must be a {expect.__name__} mapping, got {type(data).__name__}", source=name)
    return data


def dump_yaml(data: Any) -> str:
    """YAML text of ``data`` (keys in the given order, block style)."""
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False)
