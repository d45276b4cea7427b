"""The chassis adaption (Angerer et al. 2019) under its established module name: every name of
:mod:`evbench.design.chassis` (``design_chassis``, ``design_concept``, ``DesignTargets``, ``DesignReport``,
``UndersteerModel``, ...), re-exported lazily."""

from __future__ import annotations

from . import chassis as _chassis

__all__ = list(_chassis.__all__)


def __getattr__(name: str):
    return getattr(_chassis, name)
