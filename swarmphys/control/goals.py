"""Where a bearing-defined drive of the planner (7.2.2, 8.1.4) lies in the world.

The robots define a goal by bearings to their neighbours; the visual-homing controller the
thesis assumes converges to it. These functions compute that point from the slots' true poses.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from swarmphys.algorithms.placement import ApexDrive, BisectorDrive, Drive, RayDrive, RaysMeet

__all__ = ["goal_point", "unit"]

Point = tuple[float, float]


def unit(a: Point, b: Point) -> tuple[float, float, float]:
    """Unit vector from a to b and the distance (+x and 0 when a == b)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    d = math.hypot(dx, dy)
    return (dx / d, dy / d, d) if d > 0 else (1.0, 0.0, 0.0)


def _ray_limit(origin: Point, u: tuple[float, float], centre: Point, radius: float) -> float:
    """Largest t >= 0 with |origin + t u - centre| <= radius (0 if never)."""
    fx, fy = origin[0] - centre[0], origin[1] - centre[1]
    bq = fx * u[0] + fy * u[1]
    cq = fx * fx + fy * fy - radius * radius
    disc = bq * bq - cq
    return max(0.0, -bq + math.sqrt(disc)) if disc >= 0 else 0.0


def goal_point(
    drive: Drive,
    where: Mapping[int, Point],
    heading: Mapping[int, float],
    reach: float,
    visibility: float,
) -> Point:
    """World point of a bearing-defined drive; `where`/`heading` give each slot's true pose,
    `reach` is where a link is about to break (the goals of the test drives sit there)."""
    if isinstance(drive, ApexDrive):
        pi, pj = where[drive.i], where[drive.j]
        ux, uy, d = unit(pi, pj)
        h = math.sqrt(max(reach**2 - (d / 2) ** 2, 0.0))
        nx, ny = -uy * drive.side, ux * drive.side  # left normal of i->j, times side
        return ((pi[0] + pj[0]) / 2 + h * nx, (pi[1] + pj[1]) / 2 + h * ny)
    if isinstance(drive, BisectorDrive):
        pi, pj, pk = where[drive.i], where[drive.j], where[drive.k]
        aj = math.atan2(pj[1] - pi[1], pj[0] - pi[0])
        ak = math.atan2(pk[1] - pi[1], pk[0] - pi[0])
        wedge = ((ak - aj) if drive.side > 0 else (aj - ak)) % (2 * math.pi)
        a = aj + drive.side * wedge / 2
        u = (math.cos(a), math.sin(a))
        t = min(reach, _ray_limit(pi, u, pj, reach), _ray_limit(pi, u, pk, reach))
        return (pi[0] + t * u[0], pi[1] + t * u[1])
    if isinstance(drive, RayDrive):
        pi = where[drive.i]
        a = heading[drive.i] + drive.bearing
        return (pi[0] + reach * math.cos(a), pi[1] + reach * math.sin(a))
    if isinstance(drive, RaysMeet):
        return _rays_meet(drive, where, heading, visibility)
    raise TypeError(drive)


def _rays_meet(
    drive: RaysMeet, where: Mapping[int, Point], heading: Mapping[int, float], visibility: float
) -> Point:
    """Where the two rays meet ahead of both within r_v; else the equilateral apex on the edge."""
    pi, pj = where[drive.i], where[drive.j]
    ai, aj = heading[drive.i] + drive.bearing_i, heading[drive.j] + drive.bearing_j
    ui, uj = (math.cos(ai), math.sin(ai)), (math.cos(aj), math.sin(aj))
    den = ui[0] * uj[1] - ui[1] * uj[0]
    if abs(den) > 1e-9:
        rx, ry = pj[0] - pi[0], pj[1] - pi[1]
        t = (rx * uj[1] - ry * uj[0]) / den
        s = (rx * ui[1] - ry * ui[0]) / den
        if 0 < t < visibility and 0 < s < visibility:
            return (pi[0] + t * ui[0], pi[1] + t * ui[1])
    d = math.dist(pi, pj)  # rays do not meet ahead: the equilateral apex on the edge
    return (pi[0] + d * ui[0], pi[1] + d * ui[1])
