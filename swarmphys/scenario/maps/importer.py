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
) -> MapImport:
    """A map file as a validated Scenario (map frame, one base station) and what the import did."""
    path = Path(path)
    if not (isinstance(radius, int | float) and radius > 0 and math.isfinite(radius)):
        raise ScenarioError(str(path), "robot.radius", f"must be greater than 0, got {radius!r}")
    m = read_map(path, free_thresh=free_thresh, occupied_thresh=occupied_thresh, resolution=resolution)
    poly, where, report = polygonise(m, float(radius), base, tolerance)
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
    map_keys = {"name", "description", "free_thresh", "occupied_thresh", "resolution", "tolerance"}
    scn = import_map(
        path,
        radius=radius,
        visibility=visibility,
        base=base,
        **{k: v for k, v in overrides.items() if k in map_keys},
    ).scenario
    rest = {k: v for k, v in overrides.items() if k not in map_keys and v is not None}
    return scn.with_overrides(**rest) if rest else scn
