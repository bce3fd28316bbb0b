"""A robot driving home along a route of waypoints (8.1.3: a redundant robot returns to its base
station past the other robots' places), going round the bodies in the way."""

from __future__ import annotations

import math

from swarmphys.control.mover import Mover
from swarmphys.control.rules import ROUTE_STALL_STEPS, WAYPOINT_PASSED, Progress
from swarmphys.control.steering import Steering

__all__ = ["drive_route"]

Point = tuple[float, float]


def drive_route(m: Mover, rid: int, route: list[Point], near: float) -> bool:
    """Drive one robot through `route` (waypoints that may be other robots' places) to its last
    point; a waypoint counts as passed within `near` of it (at least WAYPOINT_PASSED R). Returns
    whether it reached the last point."""
    w = m.world
    w.set_driven(rid, True)
    steering = Steering(m)
    reached = False
    for k, point in enumerate(route):
        last = k == len(route) - 1
        tol = m.tolerance if last else max(near, WAYPOINT_PASSED * m.robot.radius)
        progress = Progress(m.robot.radius)
        for _ in range(m.step_budget(w.position(rid), point)):
            p = w.position(rid)
            dist = math.dist(p, point)
            if dist <= tol:
                reached = last
                break
            progress.update(dist)
            if progress.stalled(ROUTE_STALL_STEPS):
                break
            steering.command(rid, p, point, {})
            m.step()
    w.set_driven(rid, False)
    w.drain_touches()
    return reached
