"""The package of a vehicle: dimensional concept, drive units, battery installation space, cells, interior.

:func:`package` runs the seed 004 §3 design chain on a :class:`~evbench.params.Vehicle`:

1. exterior (L101, L103, W103, H100, H156, tracks, tyres; overhang split by body style),
2. horizontal seat positions (L113, L115-2 regression -> L50-2),
3. drive units (eq. 1 machine scaling, two-stage gearbox) placed front/coaxial/rear of their axle,
4. wheel arches (tyre size, steering angle from the turning circle) and the battery limits (§3.1.2),
5. battery width (Fig. 5 variant), height (cell height + allowances), areas (Fig. 4),
6. cell filling with the real series × parallel configuration (§3.1.5) -> gross and net energy,
7. vertical chains (floor, H30, roof) -> H61-1, H61-2; lateral space; trunk (§3.3).

Every value that is not in the vehicle is a documented default and is listed in
``Package.assumptions`` (name -> value and source).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from functools import cache
from typing import TYPE_CHECKING

from ...core.errors import InputError
from ...core.yaml_io import read_yaml
from ...data.registry import data_path
from ...params.vehicle import Axle, DriveLayout, Vehicle
from . import defaults as d
from .battery_space import (
    INTEGRATIONS,
    WIDTH_VARIANTS,
    BatteryArea,
    BatteryLimits,
    WheelArch,
    battery_areas,
    battery_limits,
    battery_width_m,
    pack_height_m,
    steering_angles_rad,
    wheel_arch,
)
from .cells import CellFill, FillArea, fill_cells, format_statistics

if TYPE_CHECKING:
    from .calibration import PackageFactorFit
from .drive_unit import (
    INVERTER_MASS_PER_KW_KG,
    DriveUnitPackage,
    gearbox_geometry,
    machine_geometry,
    place_drive_unit,
)
from .interior import SeatRow, Trunk, l115_2_m, seat_row, trunk
from .sae import DimensionalConcept, Manikin95

ORIENTATIONS = ("front", "coaxial", "rear")


@dataclass(frozen=True)
class PackagingOptions:
    """Package inputs the spec sheet does not carry; ``None`` = per-vehicle data file or documented default.

    Lengths in m. ``machine_orientation_front``/``_rear``: machine "front", "coaxial" or "rear" of the axle.
    ``trunk_contour``: (rear wall height share, top setback share) of the simple contour.
    """

    integration: str | None = None
    battery_width_variant: str | None = None
    second_level: bool | None = None
    tunnel: bool | None = None
    machine_orientation_front: str | None = None
    machine_orientation_rear: str | None = None
    cell_height_m: float | None = None
    h30_1_m: float | None = None
    h30_2_m: float | None = None
    l113_m: float | None = None
    turning_circle_m: float | None = None
    glass_roof: bool | None = None
    h252_m: float | None = None
    battery_length_m: float | None = None
    trunk_contour: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        checks = (("integration", INTEGRATIONS), ("battery_width_variant", WIDTH_VARIANTS),
                  ("machine_orientation_front", ORIENTATIONS), ("machine_orientation_rear", ORIENTATIONS))  # fmt: skip
        for name, allowed in checks:
            v = getattr(self, name)
            if v is not None and v not in allowed:
                raise InputError(f"unknown value {v!r}; accepted: {', '.join(allowed)}", field=name)
        ranges = {"cell_height_m": (0.03, 0.30), "h30_1_m": (0.15, 0.50), "h30_2_m": (0.15, 0.50),
                  "l113_m": (0.5, 3.0), "turning_circle_m": (7.0, 16.0), "h252_m": (0.3, 1.2),
                  "battery_length_m": (0.3, 4.0)}  # fmt: skip
        for name, (lo, hi) in ranges.items():
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and lo <= v <= hi):
                raise InputError(f"{v} outside {lo}-{hi} m", field=name)
        if self.trunk_contour is not None:
            a, b = self.trunk_contour
            if not (0.0 <= a <= 1.0 and 0.0 <= b <= 0.9):
                raise InputError("trunk_contour shares outside (0-1, 0-0.9)", field="trunk_contour")


@cache
def vehicle_package_data() -> dict[str, dict]:
    """Per-vehicle package facts of ``data/packaging/vehicles.yaml`` (id -> dict)."""
    return read_yaml(data_path("packaging/vehicles.yaml"), expect=dict)


@dataclass(frozen=True)
class Package:
    """Result of the packaging simulation of one vehicle (SI; x rearwards from the front axle, z above ground)."""

    vehicle_id: str
    body: str
    integration: str
    concept: DimensionalConcept
    manikin: Manikin95
    front_row: SeatRow
    rear_row: SeatRow
    drive_units: dict[str, DriveUnitPackage]
    arches: tuple[WheelArch, WheelArch]
    limits: BatteryLimits
    areas: tuple[BatteryArea, ...]
    fill: CellFill
    trunk: Trunk
    net_over_gross: float
    tire_radius_m: tuple[float, float]
    tire_width_m: tuple[float, float]
    track_m: tuple[float, float]
    elbow_room_m: float
    tunnel_width_m: float
    assumptions: dict[str, str] = field(default_factory=dict)

    @property
    def gross_energy_j(self) -> float:
        """Gross battery energy from the cell filling, J."""
        return self.fill.gross_energy_j

    @property
    def net_energy_j(self) -> float:
        """Net (usable) energy = gross × fleet net/gross factor, J."""
        return self.fill.gross_energy_j * self.net_over_gross

    @property
    def metrics(self) -> dict[str, float]:
        """Package numbers in I/O units (mm, kWh, litres, kg); all finite."""
        c = self.concept
        du_mass = sum(u.mass_kg for u in self.drive_units.values())
        return {
            "battery_length_mm": self.limits.length_m * 1e3,
            "battery_width_mm": self.limits.width_m * 1e3,
            "battery_height_mm": self.limits.height_m * 1e3,
            "battery_gross_kwh": self.gross_energy_j / 3.6e6,
            "battery_net_kwh": self.net_energy_j / 3.6e6,
            "cell_length_mm": self.fill.cell_length_m * 1e3,
            "cell_width_mm": self.fill.cell_width_m * 1e3,
            "cell_height_mm": self.fill.cell_height_m * 1e3,
            "cells": float(self.fill.n_cells),
            "h61_1_mm": c.h61_1_m * 1e3,
            "h61_2_mm": c.h61_2_m * 1e3,
            "l50_2_mm": c.l50_2_m * 1e3,
            "l53_1_mm": c.l53_1_m * 1e3,
            "l53_2_mm": c.l53_2_m * 1e3,
            "h5_1_mm": c.h5_1_m * 1e3,
            "h5_2_mm": c.h5_2_m * 1e3,
            "h252_mm": c.h252_m * 1e3,
            "h297_2_mm": c.h297_2_m * 1e3,
            "l209_2_mm": c.l209_2_m * 1e3,
            "w201_mm": c.w201_m * 1e3,
            "trunk_volume_l": self.trunk.volume_m3 * 1e3,
            "drive_units_mass_kg": du_mass,
            "elbow_room_mm": self.elbow_room_m * 1e3,
        }

    def to_dataframe(self):
        """The battery areas as a table (one row per area, mm and cell counts)."""
        import pandas as pd

        rows = []
        for a in self.areas:
            nx, ny, along_x = self.fill.grid_per_area.get(a.name, (0, 0, True))
            rows.append({"area": a.name, "x0_mm": a.x0_m * 1e3, "x1_mm": a.x1_m * 1e3, "y0_mm": a.y0_m * 1e3,
                         "y1_mm": a.y1_m * 1e3, "z0_mm": a.z0_m * 1e3, "height_mm": a.height_m * 1e3,
                         "grid_x": nx, "grid_y": ny, "cell_length_along_x": along_x,
                         "cells": self.fill.cells_per_area.get(a.name, 0)})  # fmt: skip
        return pd.DataFrame(rows)

    def plot(self, path: str | None = None):
        """Side and top view of the package; returns (fig, axes); saves PNG/SVG when ``path`` is given."""
        from ...report.package_plot import plot_package

        return plot_package(self, path)


def _option(name: str, given, vdata: dict, key: str, default, note: str, assumptions: dict[str, str]):
    if given is not None:
        assumptions[name] = f"{given} (given option)"
        return given
    if key in vdata:
        val = vdata[key]
        assumptions[name] = f"{val} (data/packaging/vehicles.yaml: {vdata.get('note', '')})"
        return val
    assumptions[name] = f"{default} ({note})"
    return default


def package(
    vehicle: Vehicle,
    options: PackagingOptions | None = None,
    package_factor: float | None = None,
    net_over_gross: float | None = None,
    factors: PackageFactorFit | None = None,
) -> Package:
    """Run the packaging simulation of seed 004 §3 on ``vehicle`` (see the module docstring).

    ``package_factor`` (cell pitch / cell size) and ``net_over_gross`` default to the shipped-fleet fits;
    ``factors`` replaces the shipped package-factor fit (e.g. one refitted on a user's fleet).
    Geometry that does not close raises :class:`~evbench.core.errors.InputError` naming the chain.
    """  # fmt: skip
    opts = options or PackagingOptions()
    space = _space(vehicle, opts)
    a: dict[str, str] = space["assumptions"]
    fmt = vehicle.battery.cell_format.value
    if package_factor is None:
        from .calibration import shipped_package_factors

        fit = factors or shipped_package_factors()
        package_factor = fit.factor_for(fmt)
        a["package_factor"] = f"{package_factor:.3f} ({fit.note_for(fmt)})"
    else:
        a["package_factor"] = f"{package_factor:.3f} (given)"
    if net_over_gross is None:
        from ...params.spec_sheet import shipped_fleet_statistics

        ratio = shipped_fleet_statistics().net_over_gross
        net_over_gross = ratio.value
        a["net_over_gross"] = f"{ratio.value:.4f} ({ratio.note})"
    n_cells = vehicle.battery.cells_series * vehicle.battery.cells_parallel
    fill = fill_cells([FillArea(ar.name, ar.length_m, ar.width_m) for ar in space["areas"]], n_cells, fmt,
                      space["cell_height_m"], package_factor, chain=space["chain"])  # fmt: skip
    return Package(fill=fill, net_over_gross=net_over_gross, **{k: v for k, v in space.items()
                                                                  if k not in ("cell_height_m", "chain")})  # fmt: skip


def _space(v: Vehicle, opts: PackagingOptions) -> dict:
    """Everything of the package except the cell filling (used by the package-factor calibration)."""
    vdata = vehicle_package_data().get(v.id, {})
    a: dict[str, str] = {}
    body = v.body_type.value
    dim = v.dimensions
    man = Manikin95()
    tf, tr = v.tires.front, v.tires.rear
    r_f, r_r = tf.unloaded_radius_m, tr.unloaded_radius_m
    zc_f, zc_r = tf.dynamic_radius_m, tr.dynamic_radius_m  # static wheel-centre heights (loaded radius)
    l101, l103 = dim.wheelbase_m, dim.length_m
    share = d.FRONT_OVERHANG_SHARE.get(body, d.FRONT_OVERHANG_SHARE_OTHER)
    l104 = share * (l103 - l101)
    l105 = l103 - l101 - l104
    a["L104/L105 split"] = f"front share {share} of the overhang L103-L101 (default for {body})"

    # --- horizontal seat positions (§3.3.2) ---
    l113 = opts.l113_m
    if l113 is None:
        l113 = v.chassis.seat_x_from_front_axle_m
        a["L113"] = (
            f"{l113 * 1e3:.0f} mm = chassis.seat_x_from_front_axle_m ({v.estimated.get('chassis.seat_x_from_front_axle_m', 'given')})"  # noqa: E501
        )
    else:
        a["L113"] = f"{l113 * 1e3:.0f} mm (given option)"
    l115 = l115_2_m(l101, l113)
    a["L115-2"] = (
        f"{l115 * 1e3:.0f} mm = {d.L115_2_COEFFICIENTS} . (1, L101, L113) (assumed regression, no interior data shipped)"  # noqa: E501
    )
    x_sgrp1, x_sgrp2 = l113, l101 - l115
    if x_sgrp2 <= x_sgrp1 + 0.4:
        raise InputError(f"seat rows overlap: SgRP-1 at L113 {l113 * 1e3:.0f} mm, SgRP-2 at L101 - L115-2 "
                         f"{x_sgrp2 * 1e3:.0f} mm; accepted: L50-2 > 400 mm", field="l113_m")  # fmt: skip

    # --- drive units (§3.2) ---
    units: dict[str, DriveUnitPackage] = {}
    for du in v.drive_units:
        ax = du.axle.value
        axle_x = 0.0 if du.axle == Axle.FRONT else l101
        axle_z = zc_f if du.axle == Axle.FRONT else zc_r
        if du.layout == DriveLayout.IN_WHEEL:
            a[f"drive_units.{ax}"] = "in-wheel: no central unit in the package, machines in the wheels"
            continue
        default_or = "front" if du.axle == Axle.FRONT else "rear"
        key = f"machine_orientation_{ax}"
        orient = _option(key, getattr(opts, key), vdata, key, default_or,
                         "default: machine away from the cabin, battery-maximising", a)  # fmt: skip
        machine = machine_geometry(du.motor_type.value, du.peak_torque_nm)
        gearbox = gearbox_geometry(du.peak_torque_nm, du.gear_ratio)
        inverter_kg = INVERTER_MASS_PER_KW_KG * du.peak_power_w / 1e3
        units[ax] = place_drive_unit(ax, orient, axle_x, axle_z, machine, gearbox, inverter_kg)

    # --- wheel arches and battery limits (§3.1.2-3.1.3) ---
    d_turn = opts.turning_circle_m
    if d_turn is None:
        c0, c1 = d.TURNING_CIRCLE_COEFFICIENTS
        d_turn = c0 + c1 * l101
        a["turning_circle"] = f"{d_turn:.2f} m = {c0} + {c1} L101 (default)"
    _, inner = steering_angles_rad(l101, dim.track_front_m, tf.width_m, d_turn)
    arches = (wheel_arch("front", 0.0, dim.track_front_m, r_f, tf.width_m, inner),
              wheel_arch("rear", l101, dim.track_rear_m, r_r, tr.width_m, 0.0))  # fmt: skip
    variant = _option("battery_width_variant", opts.battery_width_variant, vdata, "battery_width_variant", "wide",
                      "default Fig. 5 variant for a dedicated BEV floor pack", a)  # fmt: skip
    w_batt = battery_width_m(variant, dim.width_m, dim.track_rear_m, tr.width_m)
    fstats = format_statistics(v.battery.cell_format.value)
    cell_h = opts.cell_height_m
    if cell_h is None:
        if "cell_height_mm" in vdata:
            cell_h = vdata["cell_height_mm"] * 1e-3
            a["cell_height"] = f"{cell_h * 1e3:.0f} mm (data/packaging/vehicles.yaml)"
        else:
            cell_h = fstats.height_m
            a["cell_height"] = f"{cell_h * 1e3:.0f} mm (median height of the {fstats.cell_format} cells in cells.yaml)"
    else:
        a["cell_height"] = f"{cell_h * 1e3:.0f} mm (given option)"
    h_pack = pack_height_m(cell_h)
    a["battery_height"] = (f"cell {cell_h * 1e3:.0f} + module {d.MODULE_ALLOWANCE_M * 1e3:.0f} + base "
                           f"{d.HOUSING_BASE_M * 1e3:.0f} + lid {d.HOUSING_LID_M * 1e3:.0f} + cooling "
                           f"{d.COOLING_PLATE_M * 1e3:.0f} mm (defaults)")  # fmt: skip
    limits = battery_limits(l101, w_batt, arches, units.get("front"), units.get("rear"),
                            v.drive_unit(Axle.FRONT) is not None, v.drive_unit(Axle.REAR) is not None, h_pack,
                            opts.battery_length_m)  # fmt: skip
    integration = _option("integration", opts.integration, vdata, "integration", "highfloor",
                          "default integration principle", a)  # fmt: skip
    second = bool(_option("second_level", opts.second_level, vdata, "second_level", False, "default: none", a))
    tunnel_on = bool(_option("tunnel", opts.tunnel, vdata, "tunnel", False, "default: no raised tunnel (highfloor)", a))
    w20 = v.chassis.seat_y_m
    a["W20-1"] = f"{abs(w20) * 1e3:.0f} mm = |chassis.seat_y_m| ({v.estimated.get('chassis.seat_y_m', 'given')})"
    tunnel_w = max(2 * abs(w20) - d.SEAT_WIDTH_M, 0.0)
    areas = battery_areas(integration, limits, dim.ground_clearance_m, x_sgrp1, x_sgrp2, tunnel_w, second, tunnel_on)
    a["H156"] = (
        f"{dim.ground_clearance_m * 1e3:.0f} mm battery underside = ground clearance ({v.estimated.get('dimensions.ground_clearance_m', 'given')})"  # noqa: E501
    )

    # --- vertical chain (§3.3.1) ---
    top = {ar.name: ar.top_m for ar in areas}
    base_top = top.get("underbody", dim.ground_clearance_m + h_pack)
    low_floor = dim.ground_clearance_m + d.FLOOR_STRUCTURE_M
    raised = base_top + d.FLOOR_GAP_M
    floor_front = raised if integration == "highfloor" else low_floor
    floor_rear = low_floor if integration == "lowfloor" else raised
    h30_1 = _option("H30-1", opts.h30_1_m, vdata, "h30_1_m", d.H30_1_DEFAULT_M.get(body, d.H30_1_OTHER_M),
                    f"default for {body}", a)  # fmt: skip
    h30_2 = _option("H30-2", opts.h30_2_m, vdata, "h30_2_m", d.H30_2_DEFAULT_M.get(body, d.H30_2_OTHER_M),
                    f"default for {body}", a)  # fmt: skip
    a["H30-1"] = f"{h30_1 * 1e3:.0f} mm " + a["H30-1"].split(" ", 1)[1]
    a["H30-2"] = f"{h30_2 * 1e3:.0f} mm " + a["H30-2"].split(" ", 1)[1]
    glass = bool(_option("glass_roof", opts.glass_roof, vdata, "glass_roof", False, "default: metal roof", a))
    roof = d.GLASS_ROOF_THICKNESS_M if glass else d.ROOF_THICKNESS_M
    drop_r = d.ROOF_DROP_REAR_M.get(body, d.ROOF_DROP_REAR_OTHER_M)
    a["roof"] = (f"thickness {roof * 1e3:.0f} mm, drop at row 1 {d.ROOF_DROP_FRONT_M * 1e3:.0f} mm, at row 2 "
                 f"{drop_r * 1e3:.0f} mm ({body}) (defaults)")  # fmt: skip
    hl1 = dim.height_m - d.ROOF_DROP_FRONT_M - roof
    hl2 = dim.height_m - drop_r - roof
    chain1 = (f"H100 {dim.height_m * 1e3:.0f} - roof {(roof + d.ROOF_DROP_FRONT_M) * 1e3:.0f} vs floor "
              f"{floor_front * 1e3:.0f} (H156 {dim.ground_clearance_m * 1e3:.0f} + {integration} battery) + H30-1 "
              f"{h30_1 * 1e3:.0f} mm")  # fmt: skip
    chain2 = (f"H100 {dim.height_m * 1e3:.0f} - roof {(roof + drop_r) * 1e3:.0f} vs floor {floor_rear * 1e3:.0f} + "
              f"H30-2 {h30_2 * 1e3:.0f} mm")  # fmt: skip
    front = seat_row(1, x_sgrp1, floor_front, h30_1, hl1, man, chain1)
    rear = seat_row(2, x_sgrp2, floor_rear, h30_2, hl2, man, chain2)
    for ar in areas:  # battery boxes under a seat must stay below the cushion
        for row, x0, x1 in ((front, x_sgrp1 - d.FRONT_SEAT_LENGTH_M, x_sgrp1 + d.SEAT_REAR_OF_SGRP_M),
                            (rear, x_sgrp2 - d.REAR_SEAT_LENGTH_M, x_sgrp2 + d.SEAT_REAR_OF_SGRP_M)):  # fmt: skip
            under = ar.x0_m < x1 and ar.x1_m > x0
            limit = row.sgrp_z_m - d.SEAT_CUSHION_DEPTH_M
            if under and ar.top_m > limit + 1e-9 and not (ar.name == "underbody" and integration == "highfloor"):
                raise InputError(
                    f"battery area {ar.name} top {ar.top_m * 1e3:.0f} mm collides with seat row {row.row}: SgRP "
                    f"{row.sgrp_z_m * 1e3:.0f} mm - cushion {d.SEAT_CUSHION_DEPTH_M * 1e3:.0f} mm = "
                    f"{limit * 1e3:.0f} mm; accepted: lower cells, a higher H30-{row.row} or no {ar.name}",
                    field="integration")  # fmt: skip
    if front.heel_x_m < 0:
        raise InputError(f"front legroom chain does not close: L113 {l113 * 1e3:.0f} mm - L53-1 "
                         f"{front.l53_m * 1e3:.0f} mm puts the heel ahead of the front axle", field="l113_m")  # fmt: skip

    # --- lateral (§3.3.3) ---
    side = d.SIDE_STRUCTURE_M.get(body, d.SIDE_STRUCTURE_OTHER_M)
    elbow = dim.width_m / 2 - side - (abs(w20) + man.elbow_half_width_m)
    a["lateral"] = (
        f"side structure {side * 1e3:.0f} mm, elbow half width {man.elbow_half_width_m * 1e3:.0f} mm (defaults)"
    )

    # --- trunk (§3.3.1-3.3.3) ---
    rear_unit = units.get("rear")
    if opts.h252_m is not None:
        h252, why = opts.h252_m, "given option"
    elif rear_unit is not None:
        h252 = rear_unit.z_max_m + d.TRUNK_DRIVE_UNIT_GAP_M
        why = f"rear drive unit top {rear_unit.z_max_m * 1e3:.0f} mm + {d.TRUNK_DRIVE_UNIT_GAP_M * 1e3:.0f} mm"
    else:
        h252 = zc_r + d.TRUNK_FLOOR_ABOVE_AXLE_M
        why = f"no rear drive unit: rear wheel centre + {d.TRUNK_FLOOR_ABOVE_AXLE_M * 1e3:.0f} mm (default)"
    a["H252"] = f"{h252 * 1e3:.0f} mm ({why})"
    if opts.trunk_contour is None:
        a["trunk_contour"] = f"simple contour of defaults for {body} (rear wall share, top setback share)"
    tr_ = trunk(body, rear, man, l101, l105, dim.track_rear_m, tr.width_m, h252, why, opts.trunk_contour)

    concept = DimensionalConcept(
        l101_m=l101, l103_m=l103, l104_m=l104, l105_m=l105, l113_m=l113, l53_1_m=front.l53_m,
        l99_1_m=front.heel_x_m, l50_2_m=x_sgrp2 - x_sgrp1, l53_2_m=rear.l53_m, l115_2_m=l115,
        l209_2_m=tr_.l209_2_m, h100_m=dim.height_m, h156_m=dim.ground_clearance_m, h5_1_m=front.sgrp_z_m,
        h5_2_m=rear.sgrp_z_m, h30_1_m=h30_1, h30_2_m=h30_2, h61_1_m=front.h61_m, h61_2_m=rear.h61_m,
        h252_m=h252, h297_2_m=tr_.h297_2_m, w103_m=dim.width_m, w20_1_m=abs(w20), w201_m=tr_.w201_m,
        front_wheel_centre_height_m=zc_f,
    )  # fmt: skip
    chain = f"L_batt {limits.length_m * 1e3:.0f} mm x W_batt {limits.width_m * 1e3:.0f} mm ({integration})"
    return {
        "vehicle_id": v.id, "body": body, "integration": integration, "concept": concept, "manikin": man,
        "front_row": front, "rear_row": rear, "drive_units": units, "arches": arches, "limits": limits,
        "areas": tuple(areas), "trunk": tr_, "tire_radius_m": (r_f, r_r), "tire_width_m": (tf.width_m, tr.width_m),
        "track_m": (dim.track_front_m, dim.track_rear_m), "elbow_room_m": elbow, "tunnel_width_m": tunnel_w,
        "assumptions": a, "cell_height_m": cell_h, "chain": chain,
    }  # fmt: skip


def options_fields() -> tuple[str, ...]:
    """Names of the :class:`PackagingOptions` fields (for the CLI/docs)."""
    return tuple(f.name for f in fields(PackagingOptions))


__all__ = ["Package", "PackagingOptions", "package", "options_fields", "replace"]
