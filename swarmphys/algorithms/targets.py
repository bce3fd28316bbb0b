"""Targets around the event (7.6.2): the corners of a regular polygon of radius d_0 centred on E.

All in the leader's frame. The leader stands on corner 0 (it is d_0 from the event) and stays;
the other robots of the group take corners 1 .. L_A - 1. When d_0 is too small for L_A bodies
to stand on the corners (a leader right beside the event), the polygon grows to the smallest
radius that fits them and the leader drives to corner 0 too (beyond the thesis).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

__all__ = ["circle_search", "min_radius", "polygon_targets"]

Point = tuple[float, float]


def polygon_targets(event: Point, n: int, radius: float | None = None) -> list[Point]:
    """The n corners of the regular n-gon centred on `event`, corner 0 toward the origin (the
    leader): with the default radius d_0 = |event| corner 0 is the origin itself.

    7.6.2 prints z_k = d_0 exp(j (2 pi k / L_A - theta_E^0)) + E_x + j E_y. Read literally (in
    either angle convention) corner 0 is the point beyond the event, 2E, not the leader, and for
    an odd L_A the leader is on no corner at all; the polygon meant (Figs. 10.2-10.4: the
    leader on a corner, the event the barycentre) is z_k = E + d_0 exp(j (theta_E^0 + pi + 2 pi k / L_A)).
    """
    ex, ey = event
    rho = math.hypot(ex, ey) if radius is None else radius
    back = math.atan2(ey, ex) + math.pi  # direction from the event to the leader
    return [
        (ex + rho * math.cos(back + 2.0 * math.pi * k / n), ey + rho * math.sin(back + 2.0 * math.pi * k / n))
        for k in range(n)
    ]


def min_radius(n: int, spacing: float) -> float:
    """The smallest circumradius at which the corners of a regular n-gon are `spacing` apart."""
    return spacing / (2.0 * math.sin(math.pi / n))


def _angles(start: float, step: float, span: float) -> Iterator[float]:
    """start, start + step, start - step, start + 2 step, ... up to half a turn either way."""
    yield start
    k = 1
    while k * step <= span + 1e-12:
        yield start + k * step
        yield start - k * step
        k += 1


def circle_search(
    centre: Point, radius: float, start: Point, ok: Callable[[Point], bool], step: float = math.radians(2.0)
) -> Point | None:
    """The point of the circle nearest `start` (in angle, either way round) that `ok` accepts,
    or None: where a target that lies in an obstacle or too close to a wall moves."""
    a0 = math.atan2(start[1] - centre[1], start[0] - centre[0])
    for a in _angles(a0, step, math.pi):
        p = (centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a))
        if ok(p):
            return p
    return None
