"""Notes of the values a design step sets or leaves, so that its vehicle reads back from its file.

A design step changes a vehicle with a note (:meth:`Vehicle.with_changes
<evbench.params.vehicle.Vehicle.with_changes>` with ``note``) and sets the dependents it wants itself; the
derivation rules (:mod:`evbench.params.derived`) do not run. A value still noted with its rule's note would
then be re-derived when the vehicle's file is read (the reader runs every rule), and the file would give
another vehicle than the step's. :func:`note_step_values` re-notes such values: one the step set (it lies in
a changed section, such as the rotor inertia of new in-wheel drive units) takes the step's note; one the step
left as it was (the springs of a car whose mass the step changed) takes the step's note with
:data:`KEPT_SUFFIX`. Both are then recorded in the file's ``kept:`` record and read back as written.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TypeVar

from pydantic import BaseModel

from . import derived

V = TypeVar("V", bound=BaseModel)  # a Vehicle (params.vehicle imports this module)

KEPT_SUFFIX = ": kept as it was before this step (not re-derived)"
"""Added to a design step's note on a derived value the step left unchanged while it changed its inputs."""


def note_step_values(data: derived.Data, estimated: dict[str, str], changed: Iterable[str], note: str) -> None:
    """Re-note, in ``estimated`` (in place), each value of ``data`` (a vehicle as dicts, after a design step's
    ``changed`` paths were set) that still has its derivation rule's note while the rule, for these inputs,
    gives another value: ``note`` on a value inside a changed path, ``note`` + :data:`KEPT_SUFFIX` on any
    other (a group note such as ``chassis.front`` is split onto the other leaves it covered)."""
    changed = set(changed)
    rules = [r for r in derived.RULES if any(derived.overlaps(c, i) for c in changed for i in r.inputs)]
    heads = {p.split(".", 1)[0] for r in rules for p in (*r.inputs, *r.targets, "drive_units")}
    view = {
        h: derived._dumped(data[h]) for h in heads & data.keys()
    }  # the rules read dicts; nothing is validated again
    for rule in rules:
        try:
            values = rule.compute(view)
        except (ValueError, TypeError, KeyError, ZeroDivisionError, StopIteration):
            continue  # an invalid input: the validation of the vehicle names it
        for path, value in values.items():
            try:
                now = derived._node(view, path.split("."))
            except (KeyError, TypeError, StopIteration):
                continue
            if now == value or derived.rule_for(estimated, path) is not rule:
                continue
            if path not in estimated:  # noted by its group (``chassis.front``): split it onto the other leaves
                derived.mark_given(estimated, path)
            suffix = "" if any(derived.overlaps(path, c) for c in changed) else KEPT_SUFFIX
            estimated[path] = note + suffix
            if derived.rule_for(estimated, path) is not None:  # the step's note names a rule's marker
                estimated[path] = "a design step's value" + suffix


def with_kept_notes(vehicle: V, changed: Iterable[str], note: str) -> V:
    """``vehicle`` (made by ``with_changes`` of the ``changed`` paths without re-deriving every rule) with
    :func:`note_step_values` applied: for a step that keeps, by design, values a rule would re-derive (a paper's
    car keeps its base car's chassis)."""
    estimated = dict(vehicle.estimated)
    note_step_values({name: getattr(vehicle, name) for name in type(vehicle).model_fields}, estimated, changed, note)
    return vehicle.model_copy(update={"estimated": estimated})
