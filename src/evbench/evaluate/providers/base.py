"""Typed description of a metric provider: its name, the keys it returns and the function."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class MetricKey:
    """One metric key of ``evbench evaluate --json``: name, unit (``1`` = dimensionless) and meaning."""

    name: str
    unit: str
    description: str


@dataclass(frozen=True)
class ProviderSpec:
    """A registered provider: ``function(vehicle, settings, *, context)`` returns the values of ``keys``.

    A value of ``None`` (or a non-finite float) is reported as a failure of that key; an
    :class:`~evbench.core.errors.EvbenchError` raised by ``function`` as a failure of the provider.
    """

    name: str
    keys: tuple[MetricKey, ...]
    function: Callable[..., Mapping[str, float | None]]

    @property
    def key_names(self) -> tuple[str, ...]:
        """The metric keys in output order."""
        return tuple(k.name for k in self.keys)


def metric_keys(*rows: tuple[str, str, str]) -> tuple[MetricKey, ...]:
    """:class:`MetricKey` objects from ``(name, unit, description)`` rows."""
    return tuple(MetricKey(*row) for row in rows)
