"""Small statistics shared by every layer that compares a value with a reference."""

from __future__ import annotations


def deviation_pct(value: float, reference: float) -> float:
    """Relative deviation of ``value`` from ``reference`` in percent: ``(value - reference) / reference · 100``.

    The one rule behind the benchmark deviation (Rosenberger et al., eq. 3, ``value`` = simulated,
    ``reference`` = real), the validation against the real cars and the real-vs-reference-model table.
    Callers handle a missing or zero ``reference``.
    """
    return (value - reference) / reference * 100.0
