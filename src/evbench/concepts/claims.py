"""Claim-by-claim comparison of a concept study with its paper, and the shipped study files.

Each paper study ships as data (``data/studies/<name>.yaml``): the paper, the vehicle with every value cited
to the paper's table or section (assumptions marked), the protocol, and the paper's claims. A claim in the
file has an ``id``, the ``claim`` in words, the paper's value (``paper``), where the paper says it
(``source``) and, for a claim evbench does not reproduce, the documented reason (``reason``). The study
module measures each claim (:class:`Measured`: evbench's figure in words and whether it agrees with the
paper's direction); :func:`compare` joins both into the claim table *claim | paper | evbench | verdict | why*.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import ClassVar

from ..core.errors import InputError
from ..core.yaml_io import read_yaml
from ..data.registry import data_path
from ..params.step_notes import with_kept_notes

STUDIES = ("parameter_adaption", "in_wheel", "ev_conversion", "battery_placement")
REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_COMPARABLE = "not comparable"
VERDICTS = (REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE)
COLUMNS = ("id", "claim", "paper", "evbench", "verdict", "why")


@dataclass(frozen=True)
class Measured:
    """evbench's answer to one claim: the figure in words and whether it agrees with the paper.

    ``agrees`` None: the claim cannot be compared (the paper gives no figure evbench can compute).
    """

    text: str
    agrees: bool | None
    why: str = ""  # extra explanation of this run (appended to the file's reason)


@dataclass(frozen=True)
class Claim:
    """One row of the claim table."""

    id: str
    claim: str
    paper: str
    evbench: str
    verdict: str
    why: str
    source: str = ""

    def as_row(self) -> dict[str, str]:
        """The row as a dict of the table's columns."""
        return {c: getattr(self, c) for c in COLUMNS}


@cache
def load_study(name: str) -> dict:
    """The shipped study file ``data/studies/<name>.yaml`` (name with ``_`` or ``-``)."""
    key = name.replace("-", "_")
    if key not in STUDIES:
        raise InputError(f"unknown paper study {name!r}; accepted: {', '.join(STUDIES)}", field="study")
    return read_yaml(data_path(f"studies/{key}.yaml"), expect=dict, source=f"studies/{key}.yaml")


def compare(name: str, measured: dict[str, Measured]) -> tuple[Claim, ...]:
    """The claim table of study ``name``: every claim of its file with evbench's figure and the verdict.

    A claim without a measurement is reported as not comparable (never dropped).
    """
    rows = []
    for c in load_study(name)["claims"]:
        m = measured.get(c["id"], Measured("not evaluated in this run", None))
        if m.agrees is None:
            verdict = NOT_COMPARABLE
            why = c.get("reason_not_comparable", c.get("reason", ""))
        elif m.agrees:
            verdict = REPRODUCED
            why = c.get("why_reproduced", "same direction as the paper")
        else:
            verdict = NOT_REPRODUCED
            why = c.get("reason", "reason not yet documented")
        why = f"{why} {m.why}".strip()
        rows.append(Claim(c["id"], c["claim"], str(c["paper"]), m.text, verdict, why, c.get("source", "")))
    return tuple(rows)


def claims_dataframe(claims: tuple[Claim, ...]):
    """The claim table as a DataFrame (columns id, claim, paper, evbench, verdict, why)."""
    import pandas as pd

    return pd.DataFrame([c.as_row() for c in claims], columns=list(COLUMNS))


def claims_markdown(claims: tuple[Claim, ...]) -> str:
    """The claim table as Markdown (pipes in cells escaped)."""

    def cell(s: str) -> str:
        return str(s).replace("|", "\\|").replace("\n", " ")

    lines = ["| claim | paper | evbench | verdict | why |", "|---|---|---|---|---|"]
    lines += [
        f"| {cell(c.claim)} | {cell(c.paper)} | {cell(c.evbench)} | {c.verdict} | {cell(c.why)} |" for c in claims
    ]
    return "\n".join(lines)


def summary(claims: tuple[Claim, ...]) -> dict[str, int]:
    """Number of claims per verdict."""
    return {v: sum(1 for c in claims if c.verdict == v) for v in VERDICTS}


def _get(obj, path: str):
    for k in path.split("."):
        obj = getattr(obj, k)
    return obj


def study_vehicle(name: str):
    """The paper's vehicle of study ``name``: the file's ``vehicle.base`` with its ``given`` values applied.

    Each given value carries its source (listed in the vehicle's ``source`` when it changes the base; a given
    value is no longer marked estimated); values equal to the base's are left as they are.
    """
    from ..params import load_vehicle

    spec = load_study(name)["vehicle"]
    v = load_vehicle(spec["base"])
    changes, notes = {}, {}
    for path, entry in (spec.get("given") or {}).items():
        value = entry["value"]
        current = _get(v, path)
        same = current == value if isinstance(value, str) else abs(float(current) - float(value)) <= 1e-9
        if not same:
            changes[path] = value
            notes[path] = entry.get("source", "")
    if not changes:
        return v
    out = v.with_changes(changes)  # given values are no longer 'estimated'
    # the base car's chassis stays (the study's assumptions), noted so that the car's file reads back to it
    out = with_kept_notes(out, changes, spec.get("label", f"the vehicle of study {name}"))
    src = "; ".join(f"{p}: {s}" for p, s in notes.items())
    return out.model_copy(
        update={
            "id": spec.get("id", f"{v.id}_{name}"),
            "name": spec.get("label", out.name),
            "source": f"{load_study(name)['paper']} ({src}); other values from {v.id}",
        }
    )


def given_values(name: str) -> list[dict]:
    """The paper's values of study ``name`` as rows: path, value, source (for the report)."""
    spec = load_study(name)["vehicle"]
    return [
        {"path": p, "value": e["value"], "source": e.get("source", "")} for p, e in (spec.get("given") or {}).items()
    ]


class PaperClaims:
    """Mixin of a paper study's result: :attr:`claims` = the study file ``study_name``'s claims against
    :meth:`measured` (evbench's answer to each claim, from the study module's ``measure(result)``)."""

    study_name: ClassVar[str]

    def measured(self) -> dict[str, Measured]:
        """evbench's answer to each claim of the study file (by claim id): the ``measure(result)`` function
        of the result's own study module."""
        import sys

        return sys.modules[type(self).__module__].measure(self)

    @property
    def claims(self) -> tuple[Claim, ...]:
        """The paper's claims against this run."""
        return compare(self.study_name, self.measured())
