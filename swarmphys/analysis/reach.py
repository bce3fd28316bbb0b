"""What the floor lets robots reach at all (thesis 9.3, narrow passages): the region robot centres
can get to from a base station, and which points of free space a robot there could see.

Ground truth from the floor geometry and the robot size only; no run is involved.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy.spatial import cKDTree
from shapely.geometry import LineString, MultiPolygon, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from swarmphys.analysis.metrics import free_space, visible
from swarmphys.scenario.spec import Scenario

__all__ = ["body_reach", "coverable", "robot_region"]


def robot_region(scn: Scenario, free: Polygon | MultiPolygon | None = None) -> Polygon | MultiPolygon:
    """Where a robot's centre can be and get to from a base station: free space shrunk by R
    (barriers too), the components that hold a base station. `free` is the scenario's free
    space if at hand."""
    r = scn.robot.radius
    shrunk: BaseGeometry = (free_space(scn) if free is None else free).buffer(-r)
    if scn.barriers:
        shrunk = shrunk.difference(unary_union([LineString(b) for b in scn.barriers]).buffer(r))
    parts = list(getattr(shrunk, "geoms", [shrunk]))
    # a base is at least R from every wall, so it lies in (or on the edge of) its component
    reach = 1e-9 * (1.0 + r)
    keep = [p for p in parts if any(p.distance(Point(b)) <= reach for b in scn.base_stations)]
    merged = unary_union(keep) if keep else Polygon()
    return merged if isinstance(merged, Polygon | MultiPolygon) else Polygon()


def _along(coords: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """(k, 2) the points at distances `dist` along the polyline `coords`, in numpy: within
    rounding error of shapely's line_interpolate_point (to pick the points worth asking it for)."""
    seg = np.diff(coords, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    start = np.concatenate([[0.0], np.cumsum(length)])
    i = np.clip(np.searchsorted(start, dist, side="right") - 1, 0, len(seg) - 1)
    frac = np.divide(dist - start[i], length[i], out=np.zeros(len(dist)), where=length[i] > 0)
    return coords[i] + np.clip(frac, 0.0, 1.0)[:, None] * seg[i]


def _outline_points(
    region: Polygon | MultiPolygon, spacing: float, tree: cKDTree, reach: float
) -> np.ndarray:
    """Shapely's points every `spacing` along each ring of the region's outline, those that may
    lie within `reach` of a point of `tree`. Shapely walks a ring from its start for every point,
    so it is asked only for the ones :func:`_along` (off by rounding error only) puts within
    reach + spacing: none within reach is left out."""
    pts = [np.zeros((0, 2))]
    for line in shapely.get_parts(region.boundary):
        n = max(2, math.ceil(line.length / spacing) + 1)
        dist = np.linspace(0, line.length, n)
        d, _ = tree.query(_along(shapely.get_coordinates(line), dist), distance_upper_bound=reach + spacing)
        wanted = dist[np.isfinite(d)]
        if wanted.size:
            pts.append(shapely.get_coordinates(shapely.line_interpolate_point(line, wanted)))
    return np.vstack(pts)


def _grid_points(
    region: Polygon | MultiPolygon, spacing: float, near: np.ndarray, r_v: float
) -> list[np.ndarray]:
    """The points of a grid of the given spacing inside the region, over the box of the `near`
    points grown by r_v (none, or one array)."""
    minx, miny = near.min(axis=0) - r_v
    maxx, maxy = near.max(axis=0) + r_v
    rminx, rminy, rmaxx, rmaxy = region.bounds
    minx, miny, maxx, maxy = max(minx, rminx), max(miny, rminy), min(maxx, rmaxx), min(maxy, rmaxy)
    if not (maxx > minx and maxy > miny):
        return []
    mx, my = np.meshgrid(np.arange(minx, maxx + spacing, spacing), np.arange(miny, maxy + spacing, spacing))
    gx, gy = mx.ravel(), my.ravel()
    shapely.prepare(region)
    inside = shapely.contains_xy(region, gx, gy)
    return [np.column_stack([gx[inside], gy[inside]])]


def _stand_points(region: Polygon | MultiPolygon, spacing: float, near: np.ndarray, r_v: float) -> np.ndarray:
    """Points of the region a robot could stand on, within r_v of some `near` point: a grid of
    the given spacing inside it, and its outline every `spacing` (so thin parts are not missed)."""
    pts = _grid_points(region, spacing, near, r_v)
    tree = cKDTree(near)
    pts.append(_outline_points(region, spacing, tree, r_v))
    allp = np.vstack(pts)
    if not len(allp):
        return allp
    d, _ = tree.query(allp, distance_upper_bound=r_v)
    return allp[np.isfinite(d)]


def body_reach(scn: Scenario, samples: np.ndarray, region: Polygon | MultiPolygon) -> np.ndarray:
    """(s,) bool: the sample point lies within R of where a robot's body can be (2R of the robot
    region). The rest of free space is the slivers no body comes near: on raw SLAM maps the
    notches of ragged walls and the gaps between specks. The margin keeps a wall corner (within
    R / sin(theta / 2) of the region, 1.41 R for a right angle, 2 R at 60 degrees), which a
    round body never fills but every robot near it sees into, on the reachable side."""
    samples = np.asarray(samples, dtype=float).reshape(-1, 2)
    if not len(samples) or region.is_empty:
        return np.zeros(len(samples), dtype=bool)
    near = region.buffer(2.0 * scn.robot.radius)
    shapely.prepare(near)
    return np.asarray(shapely.contains_xy(near, samples[:, 0], samples[:, 1]), dtype=bool)


def coverable(scn: Scenario, samples: np.ndarray, region: Polygon | MultiPolygon | None = None) -> np.ndarray:
    """(s,) bool: a robot standing somewhere in the robot region could see the sample point
    (within r_v, no wall between). Stand points are sampled every r_v / 10 and along the
    region's outline, so a point within r_v of the region's edge is found."""
    samples = np.asarray(samples, dtype=float).reshape(-1, 2)
    out = np.zeros(len(samples), dtype=bool)
    region = robot_region(scn) if region is None else region
    if not len(samples) or region.is_empty:
        return out
    # within R of the region is seen from its nearest point of it (the disc of radius R around a
    # robot centre holds no wall), so only the rest needs sight lines
    near = region.buffer(scn.robot.radius)
    shapely.prepare(near)
    out = shapely.contains_xy(near, samples[:, 0], samples[:, 1])
    rest = np.flatnonzero(~out)
    r_v = scn.robot.visibility
    stands = _stand_points(region, r_v / 10, samples[rest], r_v) if len(rest) else np.zeros((0, 2))
    if len(stands):
        out[rest] = visible(scn, samples[rest], stands)
    return out
