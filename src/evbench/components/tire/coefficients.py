"""Magic Formula coefficient set: names, neutral defaults and the groups a ``.tir`` file must complete.

The coefficients travel into numba kernels as one numpy record (:func:`coefficient_record`, dtype
:data:`RECORD_DTYPE`), so every kernel reads ``c.PKY1`` by name — no positional indices. Names are those of the TNO/MF-Tyre property files
(PAC2002 = MF 5.2, ``FITTYP`` 6; MF 6.1/6.2, ``FITTYP`` 61/62). Conventions: SI units, ISO W-axis system
(ISO 8855 / TYDEX): positive slip angle gives negative lateral force (``PKY1 < 0`` in the files).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

# model/dimension entries carried in the tuple
_MODEL = tuple(
    """
    FITTYP LONGVL UNLOADED_RADIUS WIDTH ASPECT_RATIO RIM_RADIUS FNOMIN VERTICAL_STIFFNESS
    VERTICAL_DAMPING NOMPRES INFLPRES KPUMIN KPUMAX ALPMIN ALPMAX CAMMIN CAMMAX FZMIN FZMAX
    """.split()
)
_SCALING = tuple(
    """
    LFZO LCX LMUX LEX LKX LHX LVX LGAX LCY LMUY LEY LKY LKYC LHY LVY LGAY LTR LRES LGAZ LXAL LYKA
    LVYKA LS LSGKP LSGAL LMX LVMX LMY
    """.split()
)
_LONGITUDINAL = tuple(
    """
    PCX1 PDX1 PDX2 PDX3 PEX1 PEX2 PEX3 PEX4 PKX1 PKX2 PKX3 PHX1 PHX2 PVX1 PVX2 PPX1 PPX2 PPX3 PPX4
    RBX1 RBX2 RBX3 RCX1 REX1 REX2 RHX1 PTX1 PTX2 PTX3
    """.split()
)
_LATERAL = tuple(
    """
    PCY1 PDY1 PDY2 PDY3 PEY1 PEY2 PEY3 PEY4 PEY5 PKY1 PKY2 PKY3 PKY4 PKY5 PKY6 PKY7 PHY1 PHY2 PHY3
    PVY1 PVY2 PVY3 PVY4 PPY1 PPY2 PPY3 PPY4 PPY5 RBY1 RBY2 RBY3 RBY4 RCY1 REY1 REY2 RHY1 RHY2 RVY1
    RVY2 RVY3 RVY4 RVY5 RVY6 PTY1 PTY2
    """.split()
)
_ALIGNING = tuple(
    """
    QBZ1 QBZ2 QBZ3 QBZ4 QBZ5 QBZ9 QBZ10 QCZ1 QDZ1 QDZ2 QDZ3 QDZ4 QDZ6 QDZ7 QDZ8 QDZ9 QDZ10 QDZ11
    QEZ1 QEZ2 QEZ3 QEZ4 QEZ5 QHZ1 QHZ2 QHZ3 QHZ4 SSZ1 SSZ2 SSZ3 SSZ4 PPZ1 PPZ2
    """.split()
)
_MOMENTS = ("QSX1", "QSX2", "QSX3", "QSY1", "QSY2", "QSY3", "QSY4")

NAMES: tuple[str, ...] = _MODEL + _SCALING + _LONGITUDINAL + _LATERAL + _ALIGNING + _MOMENTS

MFCoefficients = namedtuple("MFCoefficients", NAMES)
MFCoefficients.__doc__ = "All Magic Formula coefficients of one tyre by TNO name (floats, SI)."
RECORD_DTYPE = np.dtype([(name, np.float64) for name in NAMES])


def coefficient_record(coefficients) -> np.void:
    """The coefficient set as the numpy record (:data:`RECORD_DTYPE`) that the numba kernels take."""
    return np.array([tuple(float(v) for v in coefficients)], dtype=RECORD_DTYPE)[0]


# Keys without which the pure-slip forces cannot be evaluated: a file lacking one is rejected.
REQUIRED: tuple[str, ...] = tuple(
    """
    UNLOADED_RADIUS FNOMIN PCX1 PDX1 PKX1 PCY1 PDY1 PKY1 PKY2 QBZ1 QCZ1 QDZ1
    """.split()
)
REQUIRED_MF61: tuple[str, ...] = ("PKY4", "NOMPRES")

# Groups that are used together: either all of a group's keys are in the file, or none (then the
# generic values below are used and recorded in ``Tire.defaulted``).
GROUPS: dict[str, tuple[str, ...]] = {
    "combined_fx": ("RBX1", "RBX2", "RCX1"),
    "combined_fy": ("RBY1", "RBY2", "RCY1"),
    "relaxation": ("PTX1", "PTY1", "PTY2"),
}
# Generic combined-slip weighting and relaxation of a passenger-car tyre, used only when the file is a
# pure-slip file (values of the shipped 185/80 R14 PAC2002 file, rounded). Recorded when used.
GENERIC_GROUP_VALUES: dict[str, dict[str, float]] = {
    "combined_fx": {"RBX1": 14.9, "RBX2": -10.5, "RCX1": 1.13, "REX1": 0.62, "RHX1": 0.0},
    "combined_fy": {"RBY1": 5.5, "RBY2": 2.8, "RBY3": 0.087, "RCY1": 1.08, "REY1": 0.056},
    "relaxation": {"PTX1": 1.9, "PTX2": 0.0, "PTX3": 0.0, "PTY1": 1.85, "PTY2": 1.95},
}

_ONE = set(_SCALING) | {"LONGVL"}
# neutral value of each optional coefficient: 1 for scaling factors, 0 otherwise; a few model entries
NEUTRAL: dict[str, float] = {name: (1.0 if name in _ONE else 0.0) for name in NAMES}
NEUTRAL.update(FITTYP=6.0, LONGVL=16.7, PKY4=2.0, KPUMIN=-1.5, KPUMAX=1.5, ALPMIN=-1.5708, ALPMAX=1.5708)
NEUTRAL.update(CAMMIN=-0.2618, CAMMAX=0.2618, FZMIN=0.0, FZMAX=1e6, VERTICAL_STIFFNESS=2.0e5, VERTICAL_DAMPING=50.0)


def make_coefficients(values: dict[str, float]) -> MFCoefficients:
    """Named tuple from a complete ``{name: value}`` mapping (every name of :data:`NAMES`)."""
    return MFCoefficients(**{n: float(values[n]) for n in NAMES})
