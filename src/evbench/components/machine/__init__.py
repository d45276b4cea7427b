"""Electric machine models behind one interface: each produces a :class:`MachineMap`."""

from .generic import generic_map
from .maps import MachineMap

__all__ = ["MachineMap", "generic_map"]
