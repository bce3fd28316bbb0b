"""The geometric rules of a floor plan (formats.md): simple polygons, barriers inside the
boundary, free space left, base stations and events on the floor and clear of the walls."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry import Point as ShPoint
from shapely.ops import unary_union

from swarmphys.scenario.values import Point, ScenarioError, as_points, fmt_point

__all__ = ["Floor", "check_bases", "check_floor", "check_on_floor", "free_space"]

Wall = tuple[str, Any]  # the name a message gives the wall, and its shapely geometry
Floor = tuple[Polygon, list[Polygon], list[Wall]]  # boundary, obstacles, every wall


def _polygon(file: str, key: str, vertices: Any) -> Polygon:
    """A simple polygon with at least 3 distinct vertices, none repeated in a row."""
    pts = as_points(file, key, vertices)
    if len(set(pts)) < 3:
        raise ScenarioError(file, key, f"needs at least 3 distinct vertices, got {len(set(pts))}")
    for i in range(len(pts)):
        if pts[i] == pts[i - 1]:
            j = i if i else len(pts) - 1
            raise ScenarioError(
                file, f"{key}[{j}]", f"repeats the {'previous' if i else 'first'} vertex {fmt_point(pts[i])}"
            )
    poly = Polygon(pts)
    if poly.is_valid:
        return poly
    if poly.convex_hull.area == 0:
        raise ScenarioError(file, key, "has zero area (its vertices are collinear)")
    where = re.search(r"\[([-+0-9.eE]+) ([-+0-9.eE]+)\]", shapely.is_valid_reason(poly))
    near = f" near ({float(where[1]):g}, {float(where[2]):g})" if where else ""
    raise ScenarioError(file, key, f"self-intersecting: not a simple polygon (edges cross or touch{near})")


def _polyline(file: str, key: str, points: Any, boundary: Polygon) -> LineString:
    """An open polyline of at least 2 points, none repeated in a row, that enters the boundary."""
    pts = as_points(file, key, points)
    if len(pts) < 2:
        raise ScenarioError(file, key, f"needs at least 2 points, got {len(pts)}")
    for i in range(1, len(pts)):
        if pts[i] == pts[i - 1]:
            raise ScenarioError(file, f"{key}[{i}]", f"repeats the previous point {fmt_point(pts[i])}")
    line = LineString(pts)
    if not line.relate_pattern(boundary, "T********"):
        raise ScenarioError(file, key, "lies outside the boundary")
    return line


def check_floor(
    file: str, boundary_pts: Sequence[Point], obstacle_pts: Sequence[Any], barrier_pts: Sequence[Any]
) -> Floor:
    """Boundary, obstacles (overlapping the boundary) and every wall as (name, geometry)."""
    boundary = _polygon(file, "boundary", boundary_pts)
    obstacles = []
    for k, verts in enumerate(obstacle_pts):
        obs = _polygon(file, f"obstacles[{k}]", verts)
        if not obs.relate_pattern(boundary, "T********"):  # interiors do not meet
            raise ScenarioError(file, f"obstacles[{k}]", "lies outside the boundary")
        obstacles.append(obs)
    if boundary.difference(unary_union(obstacles)).area <= 1e-12 * boundary.area:
        raise ScenarioError(file, "obstacles", "leave no free space: they cover the whole boundary")
    walls: list[Wall] = [("the boundary", boundary.exterior)]
    walls += [(f"obstacles[{k}]", obs.exterior) for k, obs in enumerate(obstacles)]
    walls += [
        (f"barriers[{k}]", _polyline(file, f"barriers[{k}]", b, boundary)) for k, b in enumerate(barrier_pts)
    ]
    return boundary, obstacles, walls


def _check_clear(file: str, key: str, p: Point, radius: float, walls: list[Wall]) -> None:
    """A body of radius R at p touches no wall."""
    pt = ShPoint(p)
    for name, wall in walls:
        d = wall.distance(pt)
        if d < radius:
            raise ScenarioError(
                file,
                key,
                f"{fmt_point(p)} is {d:g} from a wall ({name}), closer than the robot radius R = {radius:g}",
            )


def check_bases(file: str, base_pts: Any, radius: float, floor: Floor) -> None:
    """Every base station in free space, at least R from every wall and from the other bases."""
    boundary, obstacles, walls = floor
    bases = as_points(file, "base_stations", base_pts)
    if not bases:
        raise ScenarioError(file, "base_stations", "needs at least one base station")
    for k, p in enumerate(bases):
        key, pt = f"base_stations[{k}]", ShPoint(p)
        if not boundary.covers(pt):
            raise ScenarioError(
                file, key, f"{fmt_point(p)} is not in free space: it lies outside the boundary"
            )
        for j, obs in enumerate(obstacles):
            if obs.contains(pt):
                raise ScenarioError(
                    file, key, f"{fmt_point(p)} is not in free space: it lies inside obstacles[{j}]"
                )
        _check_clear(file, key, p, radius, walls)
        for j in range(k):
            d = math.dist(p, bases[j])
            if d < 2 * radius:
                raise ScenarioError(
                    file,
                    key,
                    f"{fmt_point(p)} overlaps base_stations[{j}]: centres {d:g} apart, "
                    f"less than 2*R = {2 * radius:g}",
                )


def free_space(floor: Floor) -> Any:
    """The boundary less the obstacles (a shapely geometry)."""
    boundary, obstacles, _ = floor
    return boundary.difference(unary_union(obstacles)) if obstacles else boundary


def check_on_floor(file: str, key: str, at: Point, free: Any) -> None:
    """An event's centre mu_E lies in free space (7.6.1)."""
    if not free.contains(ShPoint(at)):
        raise ScenarioError(file, key, f"{fmt_point(at)} is not in free space (7.6.1: mu_E is on the floor)")
