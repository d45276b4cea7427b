"""Spec-sheet estimates follow the inputs they were estimated from, when a vehicle is edited.

The spec-sheet import (:func:`~evbench.params.spec_sheet.vehicle_from_spec`) is the one statement of which
estimate depends on which input: the maximum motor speed on the tyre radius, the top speed, the gear ratio
and the road load; the tyre size on the masses; the frontal area on width and height; the cell counts, DC
charging powers and AC charging efficiency on the battery; and so on. :func:`follow_spec_estimates` re-runs
it for an edited vehicle (:meth:`Vehicle.with_changes <evbench.params.vehicle.Vehicle.with_changes>`), so
that the edit gives the vehicle the import gives with the new value on the sheet row:

1. The vehicle's inputs are written into a sheet row: every value the vehicle gives, and every value whose
   estimate note is not the one the import writes for these inputs (a published fact, a design step's value);
   those stay inputs. The row is rebuilt by the import, and a value counts as a *spec estimate* when the
   rebuild gives it with the same note and value.
2. The row with the edited values is rebuilt; each spec estimate the edit does not set takes the rebuilt
   value and note. Given values are never overwritten, and a value the rebuild leaves unchanged keeps its
   bits. The derivation rules then re-derive their values from the result (:func:`derived.rederive
   <evbench.params.derived.rederive>`): they read what the sheet has no column for, such as the in-wheel
   machines in the unsprung mass (the import's chassis is a central car's).

The rebuild uses the shipped fleet statistics: an estimate fitted on another fleet has another note, so it
is not a spec estimate here and stays as it is. The rebuild skips the sheet's plausibility ranges (a study may
sweep outside them, as ``with_changes`` allows); a vehicle the sheet cannot hold is left to the other
re-derivation rules (:mod:`evbench.params.derived`).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from pydantic import ValidationError

from ..core.errors import InputError
from . import derived
from .ranges import FIELD_COLUMNS, UNIT_COLUMNS
from .spec_sheet import vehicle_from_spec

Data = dict[str, Any]
_AXLES = ("front", "rear")


def _number(factor: float) -> Callable[[Any], object]:
    return lambda v: "" if v is None else v * factor


def _text(v: Any) -> object:
    return "" if v is None else str(getattr(v, "value", v))


def _dc(factor: float) -> Callable[[Any], object]:
    return lambda v: "none" if v is None else v * factor  # None: the car has no DC charging inlet


def _inputs() -> dict[str, tuple[str, Callable[[Any], object]]]:
    """Vehicle field path -> (sheet column, SI value -> cell) of every input the import reads."""
    out: dict[str, tuple[str, Callable[[Any], object]]] = {
        path: (col, (_dc if path.startswith("charging.dc_") else _number)(factor))
        for path, (col, factor) in FIELD_COLUMNS.items()
    }
    for ax in _AXLES:
        for name, (col, factor) in UNIT_COLUMNS.items():
            out[f"drive_units.{ax}.{name}"] = (col.replace("_front", f"_{ax}"), _number(factor))
        out[f"drive_units.{ax}.motor_type"] = (f"motor_{ax}_type", _text)
        out[f"tires.{ax}.size"] = (f"tire_{ax}", _text)
        out[f"tires.{ax}.tir"] = (f"tire_{ax}_tir", _text)
    out["body_type"] = ("body", _text)
    out["battery.chemistry"] = ("cell_chemistry", _text)
    out["battery.cell_format"] = ("cell_format", _text)
    return out


INPUTS = _inputs()


_NOT_INPUTS = {"estimated", "real", "source"}


def _leaves(vehicle: Any) -> dict[str, Any]:
    """``{path: value}`` of every leaf of a vehicle or of the data ``with_changes`` validates (sub-models or
    dicts); drive units by axle name (the spelling of ``estimated``)."""
    if hasattr(vehicle, "model_dump"):
        dump = vehicle.model_dump(exclude=_NOT_INPUTS)
    else:
        dump = {k: v for k, v in vehicle.items() if k not in _NOT_INPUTS}
        for key, value in dump.items():
            if hasattr(value, "model_dump"):
                dump[key] = value.model_dump()
        dump["drive_units"] = [du.model_dump() if hasattr(du, "model_dump") else du for du in dump["drive_units"]]
    return dict(derived._leaves(dump))


def _same_value(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-15)  # the sheet's mm and kW round trip
    return _text(a) == _text(b) if hasattr(a, "value") or hasattr(b, "value") else a == b


def _row(flat: Mapping[str, Any], paths: Iterable[str]) -> dict[str, object]:
    """The sheet row giving the values of ``paths`` (inputs) of the vehicle ``flat``; every other cell empty."""
    axles = [ax for ax in _AXLES if f"drive_units.{ax}.axle" in flat]
    row: dict[str, object] = {
        "id": flat["id"],
        "name": flat["name"],
        "model_year": flat["model_year"] or "",
        "drive": "AWD" if len(axles) == 2 else {"front": "FWD", "rear": "RWD"}.get(axles[0] if axles else "", ""),
    }
    for path in paths:
        col, cell = INPUTS[path]
        row[col] = cell(flat[path])
    return row


def _rebuilt(flat: Mapping[str, Any], paths: Iterable[str], source: str):
    """``(flat leaves, estimated)`` of the import of ``_row(flat, paths)``, or None when it fails."""
    try:
        v = vehicle_from_spec(_row(flat, paths), source, check_ranges=False)  # an edit may leave the ranges
    except (InputError, ValidationError, ValueError, KeyError, TypeError, IndexError):
        return None
    return _leaves(v), v.estimated


def _spec_estimate(path: str, flat, estimated, rebuilt) -> bool:
    """Whether the vehicle's value at ``path`` is estimated with the note and value the rebuild gives."""
    note = derived.note_of(estimated, path)
    return (
        note is not None
        and note == derived.note_of(rebuilt[1], path)
        and path in rebuilt[0]
        and _same_value(flat[path], rebuilt[0][path])
    )


def _original_inputs(flat: Mapping[str, Any], estimated: Mapping[str, str], source: str):
    """The input paths of the original vehicle's row and its rebuild (None when the sheet cannot hold it)."""
    present = [p for p in INPUTS if p in flat]
    cells = {p for p in present if derived.note_of(estimated, p) is None}
    for _ in range(4):  # a value kept as an input can move the notes of others: until nothing moves
        rebuilt = _rebuilt(flat, cells, source)
        if rebuilt is None:
            return None
        more = {p for p in present if p not in cells and not _spec_estimate(p, flat, estimated, rebuilt)}
        if not more:
            return cells, rebuilt
        cells |= more
    return None


_ANALYSED: dict[int, tuple[weakref.ref, Any]] = {}  # the last originals' rows: a sweep edits one car many times


def _analysed(original):
    """``(flat leaves, input paths, rebuild)`` of ``original`` (None: the sheet cannot hold it), kept for the
    last few vehicles (frozen, so the analysis stays true)."""
    hit = _ANALYSED.get(id(original))
    if hit is not None and hit[0]() is original:
        return hit[1]
    flat = _leaves(original)
    found = _original_inputs(flat, original.estimated, f"vehicle {original.id} (changed)")
    result = None if found is None else (flat, *found)
    if len(_ANALYSED) >= 16:
        _ANALYSED.pop(next(iter(_ANALYSED)))
    _ANALYSED[id(original)] = (weakref.ref(original), result)
    return result


def _touched(path: str, changed: set[str]) -> bool:
    return any(derived.overlaps(path, c) for c in changed)


def follow_spec_estimates(original, data: Data, estimated: dict[str, str], changed: set[str], skip) -> None:
    """Set, in ``data`` and ``estimated`` (in place), every spec estimate of ``original`` that the edit
    ``changed`` (canonical paths) does not set to what the import gives for the edited inputs (module doc);
    ``skip`` names the re-derivation rules left out (``simple chassis``: the chassis stays as it is)."""
    if not any(_touched(p, changed) for p in INPUTS):
        return
    found = _analysed(original)
    if found is None:
        return
    flat, cells, before = found
    edited = _leaves(data)
    after = _rebuilt(edited, cells | {p for p in INPUTS if p in edited and _touched(p, changed)}, "an edit")
    if after is None:
        return
    follow = {
        p
        for p in after[0]
        if p in flat
        and not _touched(p, changed)
        and not (p.startswith("chassis.") and "simple chassis" in skip)
        and _spec_estimate(p, flat, original.estimated, before)
        and derived.note_of(after[1], p) is not None
    }
    moved = {path for path in follow if not _same_value(after[0][path], before[0][path])}
    for path in sorted(moved):
        _set(data, path, after[0][path])
    _follow_notes(estimated, original.estimated, before[1], after, follow)
    # the derivation rules have the last word on their values: they read what the sheet has no column for
    # (an in-wheel layout's machines in the unsprung mass), the rebuild gives a central machine's
    for head in derived.groups_to_edit(changed | moved, skip):
        _as_dicts(data, head)
    derived.rederive(data, estimated, changed | moved, skip=skip)


def spec_estimates(vehicle) -> set[str]:
    """The field paths (drive units by axle) of the spec estimates of ``vehicle``: the values the import gives,
    with the same note, for its inputs (module doc). A vehicle file records them as written
    (:func:`~evbench.params.io.vehicle_to_dict`), so that reading it can tell which ones the user left alone."""
    found = _analysed(vehicle)
    if found is None:
        return set()
    flat, _, before = found
    return {p for p in flat if _spec_estimate(p, flat, vehicle.estimated, before)}


def follow_file_estimates(data: Data, estimated: dict[str, str], unedited: set[str], source: str) -> bool:
    """Set, in the SI mapping ``data`` of a vehicle file and its ``estimated`` (in place), the spec estimates
    the file records and the user left as written (``unedited``, noted in the file) to what the import gives for
    the file's other values: the file's counterpart of :func:`follow_spec_estimates`, whose original is the
    file as it was written. Every other value of the file is an input of the rebuild and stays as it is, and
    so do the values of the derivation rules (:mod:`~evbench.params.derived`), re-derived from the file's
    values before (they read what the sheet has no column for: an in-wheel layout's unsprung mass, the regen
    limit of a car without DC inlet); a value the rebuild gives unchanged keeps its bits. Returns whether a
    value or a note changed (if not, the derivation rules have nothing new to re-derive from)."""
    flat = _leaves(data)
    unedited = {p for p in unedited if p in flat}
    after = _rebuilt(flat, {p for p in INPUTS if p in flat and p not in unedited}, source)
    if after is None:
        return False
    follow = {
        p
        for p in unedited
        if p in after[0]
        and derived.note_of(after[1], p) is not None
        and derived.rule_for(estimated, p) is None  # the derivation rules re-derived those from the file itself
    }
    moved = [path for path in sorted(follow) if not _same_value(after[0][path], flat[path])]
    for path in moved:
        derived._set(data, path, after[0][path])
    written = dict(estimated)
    _follow_notes(estimated, written, written, after, follow)
    return bool(moved) or estimated != written


def _follow_notes(estimated, original, before, after, follow: set[str]) -> None:
    """The notes of the followed values: the rebuild's, on the keys the rebuild writes them to (a note the
    rebuild gives unchanged keeps its place)."""
    leaves, followed = _prefix_counts(after[0]), _prefix_counts(follow)
    notes = {k: n for k, n in after[1].items() if k in leaves and followed.get(k) == leaves[k]}  # all followed
    for key in [k for k in estimated if k in original and original[k] == before.get(k)]:
        if key not in followed or key in notes:
            continue
        if followed[key] == leaves.get(key):
            del estimated[key]  # all followed: the rebuild's notes replace it
            continue
        # partly followed (an in-wheel unit's unsprung mass in chassis.rear is not): the rest keep the note
        under = [p for p in after[0] if p.startswith(key + ".") and derived.note_of(estimated, p)[0] == key]
        split = {p: (n[1] if p in follow and (n := derived.note_of(after[1], p)) else estimated[key]) for p in under}
        if any(n != estimated[key] for n in split.values()):
            del estimated[key]
            estimated.update(split)
    estimated.update(notes)


def _prefix_counts(paths: Iterable[str]) -> dict[str, int]:
    """How many of ``paths`` lie at or under each dotted prefix."""
    out: dict[str, int] = {}
    for path in paths:
        parts = path.split(".")
        for n in range(1, len(parts) + 1):
            key = ".".join(parts[:n])
            out[key] = out.get(key, 0) + 1
    return out


def _as_dicts(data: Data, head: str) -> None:
    """Turn the validated sub-model ``data[head]`` (the drive units: each one) into a dict to be edited."""
    node = data.get(head)
    if head == "drive_units":
        data[head] = [du.model_dump() if hasattr(du, "model_dump") else du for du in node]
    elif hasattr(node, "model_dump"):
        data[head] = node.model_dump()


def _set(data: Data, path: str, value: Any) -> None:
    """Set ``path`` in ``data``, turning the validated sub-model it lies in into a dict first."""
    _as_dicts(data, path.split(".", 1)[0])
    derived._set(data, path, value)


derived.ESTIMATE_FOLLOWERS.append(follow_spec_estimates)
