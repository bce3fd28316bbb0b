"""Where a new robot goes: the expansion rules of 8.1.4, written as bearing-defined drives.

A drive says, in the robots' own terms, where the new robot should end ("on the bisector of
i and j, where the links to both are about to break"). The controller realises it physically;
the planner never sees a coordinate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarmphys.algorithms.rips import Bearings, next_neighbour

__all__ = [
    "CORNER_ANGLE",
    "ApexDrive",
    "BisectorDrive",
    "Drive",
    "RayDrive",
    "RaysMeet",
    "edge_drive_swarmphys",
    "edge_drive_thesis",
]

CORNER_ANGLE = 2.0 * math.pi / 3.0  # Fig. 8.4: bisect when the neighbouring fence edge is closer


@dataclass(frozen=True)
class ApexDrive:
    """Along the perpendicular bisector of i-j on `side` until the links to i and j are about to
    break: the isosceles apex with legs margin * r_v (a test drive, no distance known)."""

    i: int
    j: int
    side: int


@dataclass(frozen=True)
class BisectorDrive:
    """From i along the bisector of the wedge j-i-k until a link to i, j or k is about to break."""

    i: int
    j: int
    k: int
    side: int  # the wedge turns from j to k counter-clockwise (+1) or clockwise (-1) at i


@dataclass(frozen=True)
class RaysMeet:
    """Thesis rule: where the ray from i at bearing_i meets the ray from j at bearing_j
    (both bearings in their own robot's frame)."""

    i: int
    bearing_i: float
    j: int
    bearing_j: float


@dataclass(frozen=True)
class RayDrive:
    """From i along `bearing` (i's frame) until the link to i is about to break (8.1.4, {i} in F0)."""

    i: int
    bearing: float


Drive = ApexDrive | BisectorDrive | RaysMeet | RayDrive


def _wedges(
    b: Bearings, i: int, j: int, side: int
) -> tuple[tuple[int, float] | None, tuple[int, float] | None]:
    """The neighbour met first turning into the free side at i (from j) and at j (from i)."""
    at_i = next_neighbour(b, i, j, side)
    at_j = next_neighbour(b, j, i, -side)  # the left of i->j is the right of j->i
    return at_i, at_j


def edge_drive_swarmphys(b: Bearings, i: int, j: int, side: int) -> Drive:
    """Improved rule: isosceles apex at the edge of visibility; bisect a concave corner (< 120 deg).

    The thesis's equilateral apex keeps the length of edge i-j, so one placement cut short by a
    wall spreads short edges inward; the apex where links are about to break does not.
    """
    at_i, at_j = _wedges(b, i, j, side)
    cands = []
    if at_i is not None and at_i[1] < CORNER_ANGLE:
        cands.append((at_i[1], BisectorDrive(i, j, at_i[0], side)))
    if at_j is not None and at_j[1] < CORNER_ANGLE:
        cands.append((at_j[1], BisectorDrive(j, i, at_j[0], -side)))
    if cands:
        return min(cands, key=lambda c: c[0])[1]
    return ApexDrive(i, j, side)


def edge_drive_thesis(b: Bearings, i: int, j: int, side: int) -> Drive:
    """Thesis rule (Fig. 8.4): theta_new = min(pi/3, theta_jk / 2) off the edge at each end."""
    at_i, at_j = _wedges(b, i, j, side)
    off_i = min(math.pi / 3.0, at_i[1] / 2.0) if at_i else math.pi / 3.0
    off_j = min(math.pi / 3.0, at_j[1] / 2.0) if at_j else math.pi / 3.0
    return RaysMeet(i, b[i][j] + side * off_i, j, b[j][i] - side * off_j)
