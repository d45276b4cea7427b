"""Electric machine models behind one interface: each produces a :class:`MachineMap`."""

from .generic import generic_map
from .maps import MachineMap

__all__ = ["MachineMap", "generic_map", "machine_map_for"]


def machine_map_for(drive_unit) -> MachineMap:
    """The map the simulations use for a drive unit (axle totals, standard grid).

    Hook for the powertrain models: today the generic type map scaled to the unit's torque, power and
    max speed; ``n_machines`` in-wheel machines share the axle torque.
    """
    n = drive_unit.n_machines
    single = generic_map(
        drive_unit.motor_type.value,
        drive_unit.peak_torque_nm / n,
        drive_unit.peak_power_w / n,
        drive_unit.max_speed_radps,
    )
    return single.scaled(n)
