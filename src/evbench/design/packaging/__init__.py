"""Packaging of a BEV concept (seed 004 §2.1, §3): SAE J1100 dimensional concept, battery installation
space and cell filling, drive-unit sizes, interior and trunk.

Main entry point: :func:`package` (vehicle -> :class:`Package`).
"""

from .calibration import PackageFactorFit, fit_package_factors, shipped_package_factors
from .cells import CellFill, cell_database, fill_cells, format_statistics
from .layout import Package, PackagingOptions, package
from .sae import SAE_CODES, DimensionalConcept, Manikin95

__all__ = [
    "SAE_CODES", "CellFill", "DimensionalConcept", "Manikin95", "Package", "PackageFactorFit",
    "PackagingOptions", "cell_database", "fill_cells", "fit_package_factors", "format_statistics", "package",
    "shipped_package_factors",
]  # fmt: skip
