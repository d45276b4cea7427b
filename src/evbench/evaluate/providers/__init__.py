"""Metric providers of ``evbench evaluate``: one module per domain, each with a typed spec of its keys.

A provider is a function ``provider(vehicle, settings, *, context) -> dict[str, float | None]`` plus a
:class:`~evbench.evaluate.providers.base.ProviderSpec` (``SPEC`` in its module) naming every key it
returns with unit and description. The registry is ``evbench.evaluate.evaluation.PROVIDERS``.
"""
