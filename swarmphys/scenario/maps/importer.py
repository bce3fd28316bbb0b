"""A ROS map file as a validated scenario: read, polygonised, with one base station."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from swarmphys.analysis.metrics import area_bound
from swarmphys.scenario.maps.floorplan import polygonise
from swarmphys.scenario.maps.read import read_map
from swarmphys.scenario.maps.report import MapReport
from swarmphys.scenario.spec import RobotSpec, Scenario, validate
from swarmphys.scenario.values import Point, ScenarioError

__all__ = ["DEFAULT_RADIUS", "DEFAULT_VISIBILITY", "MapImport", "import_map", "load_map"]

DEFAULT_RADIUS = 0.1  # m: a small indoor robot
DEFAULT_VISIBILITY = 2.5  # m

_NAME_BAD = re.compile(r"[^A-Za-z0-9._-]+")
_AREA = re.compile(r"^\s*([0-9.eE+-]+)\s*m\^?2\s*$")


def speck_cells(file: str, despeckle: str | float | None, resolution: float) -> float:
    """The despeckling size in cells: a number is cells, `A m2` (or `A m^2`) an area; None or 0
    is off (every island stays an obstacle)."""
    if despeckle is None:
        return 0.0
    text = str(despeckle)
    area = _AREA.match(text)
    try:
        value = float(area.group(1)) / (resolution * resolution) if area else float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0):
        raise ScenarioError(
            file,
            "--despeckle",
            f"expected a size in cells (4) or m^2 (0.01m2), at least 0, got {despeckle!r}",
        )
    return value


@dataclass(frozen=True)
class MapImport:
    """The scenario a map import made, and its report."""

    scenario: Scenario
    report: MapReport


def _default_name(path: Path) -> str:
    """The scenario name of a map file: its stem, or its folder's name for a file called map."""
    stem = path.stem if path.stem.lower() not in ("map", "") else path.resolve().parent.name
    return _NAME_BAD.sub("-", stem).strip("-") or "map"


def import_map(
    path: str | os.PathLike[str],
    *,
    radius: float = DEFAULT_RADIUS,
    visibility: float = DEFAULT_VISIBILITY,
    base: Point | None = None,
    name: str | None = None,
    description: str | None = None,
    free_thresh: float | None = None,
    occupied_thresh: float | None = None,
    resolution: float | None = None,
    tolerance: float | None = None,
    despeckle: str | float | None = None,
) -> MapImport:
    """A map file as a validated Scenario (map frame, one base station) and what the import did.

    Every occupied or unknown island is an obstacle; `despeckle` (cells, or `A m2`) frees the
    enclosed islands smaller than that, and the report lists them."""
    path = Path(path)
    if not (isinstance(radius, int | float) and radius > 0 and math.isfinite(radius)):
        raise ScenarioError(str(path), "robot.radius", f"must be greater than 0, got {radius!r}")
    m = read_map(path, free_thresh=free_thresh, occupied_thresh=occupied_thresh, resolution=resolution)
    specks = speck_cells(str(path), despeckle, m.resolution)
    poly, where, report = polygonise(m, float(radius), base, tolerance, specks, float(visibility))
    scn = Scenario(
        name=name or _default_name(path),
        description=description
        or f"{path.parent.name}/{path.name}: ROS map, {report.area:.0f} m^2 free, R = {radius:g}",
        boundary=tuple((float(x), float(y)) for x, y in poly.exterior.coords[:-1]),
        obstacles=tuple(tuple((float(x), float(y)) for x, y in h.coords[:-1]) for h in poly.interiors),
        base_stations=(where,),
        robot=RobotSpec(float(radius), float(visibility)),
        source=str(path),
    )
    scn = validate(scn)
    report = replace(report, bound_area=area_bound(report.area, float(visibility)))
    return MapImport(scn, report)


def load_map(
    path: str | os.PathLike[str],
    *,
    radius: float = DEFAULT_RADIUS,
    visibility: float = DEFAULT_VISIBILITY,
    base: Point | None = None,
    **overrides: Any,
) -> Scenario:
    """A map_server map (YAML + image) as a Scenario; keyword overrides as for load_scenario
    (seed=, rules=, max_robots=, ...). See :func:`import_map` for the report."""
    map_keys = {
        "name",
        "description",
        "free_thresh",
        "occupied_thresh",
        "resolution",
        "tolerance",
        "despeckle",
    }
    scn = import_map(
        path,
        radius=radius,
        visibility=visibility,
        base=base,
        **{k: v for k, v in overrides.items() if k in map_keys},
    ).scenario
    rest = {k: v for k, v in overrides.items() if k not in map_keys and v is not None}
    return scn.with_overrides(**rest) if rest else scn
