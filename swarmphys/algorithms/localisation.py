"""Localisation without maps (8.3.2): poses in the leader's frame from bearings and intensities.

A robot i that sees a localised robot j (and is seen by it) gets its pose in j's frame from
the two event distances (the inverse of eq. 7.6) and four bearings: to the event from each,
and of each other. Two constructions:

- eq. 8.1 (both see the event): the triangle (O_j, E, O_i) by Carnot's theorem, and
  Theta_i = theta_E^j + alpha_E - theta_E^i with the sign of alpha_E of footnote 10;
- i does not see the event (a wall or a pillar between): the triangle from d_j, d_i and the
  angle at O_j. It has one solution when d_i >= d_j, which holds toward the leader (the
  robot nearest the event) and along any chain that moves away from the event.

Poses are chained from the leader outward (composing frames), so a robot two hops from the
leader is localised too; with exact sensing every pose is exact up to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from swarmphys.algorithms.detection import EventReading
from swarmphys.algorithms.intensity import distance_for

__all__ = ["Localisation", "Pose", "compose", "invert", "localise", "pose_by_carnot", "pose_by_distances"]


@dataclass(frozen=True)
class Pose:
    """A pose (X, Y, Theta) in some robot's frame."""

    x: float
    y: float
    theta: float


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


def compose(outer: Pose, inner: Pose) -> Pose:
    """inner (given in the frame of `outer`) expressed in the frame `outer` is given in."""
    c, s = math.cos(outer.theta), math.sin(outer.theta)
    return Pose(
        outer.x + c * inner.x - s * inner.y,
        outer.y + s * inner.x + c * inner.y,
        _wrap(outer.theta + inner.theta),
    )


def pose_by_carnot(d_j: float, d_i: float, e_j: float, e_i: float, b_ji: float, b_ij: float) -> Pose:
    """Pose of robot i in robot j's frame, 8.3.2 steps 2-6 (j plays A_0).

    d_j, d_i: distances from the event; e_j, e_i: bearings of the event seen by j and by i;
    b_ji: bearing of i seen by j (theta_i^0); b_ij: bearing of j seen by i.
    """
    alpha_0 = abs(_wrap(b_ji - e_j))  # step 4: the angle at O_j between E and O_i
    alpha_i = abs(_wrap(b_ij - e_i))  # the angle at O_i between E and O_j
    alpha_e = max(0.0, math.pi - alpha_0 - alpha_i)
    rho = math.sqrt(max(0.0, d_j * d_j + d_i * d_i - 2.0 * d_j * d_i * math.cos(alpha_e)))  # step 5
    # Footnote 10: alpha_E is measured from E^i to E^0 counter-clockwise in the thesis's
    # clockwise bearings; with our counter-clockwise bearings the same angle runs from the
    # direction of E^0 to that of E^i, negative when O_i lies counter-clockwise of E seen from O_j.
    if _wrap(b_ji - e_j) > 0.0:
        alpha_e = -alpha_e
    theta = _wrap(e_j + alpha_e - e_i)  # eq. 8.1
    return Pose(rho * math.cos(b_ji), rho * math.sin(b_ji), theta)


def pose_by_distances(d_j: float, d_i: float, e_j: float, b_ji: float, b_ij: float) -> Pose | None:
    """Pose of robot i in j's frame when only j sees the event (None unless d_i >= d_j).

    d_i^2 = d_j^2 + rho^2 - 2 d_j rho cos(a), a the angle at O_j between E and O_i, has the roots
    rho = d_j cos a +- sqrt(d_i^2 - d_j^2 sin^2 a); with d_i >= d_j the smaller one is <= 0.
    """
    if d_i < d_j:
        return None
    a = _wrap(b_ji - e_j)
    rho = d_j * math.cos(a) + math.sqrt(max(0.0, d_i * d_i - (d_j * math.sin(a)) ** 2))
    return Pose(rho * math.cos(b_ji), rho * math.sin(b_ji), _wrap(b_ji + math.pi - b_ij))


@dataclass(frozen=True)
class Localisation:
    """Poses in the leader's frame (the leader at (0, 0, 0)), the event E^0, and how each was found."""

    leader: int
    event: tuple[float, float]
    poses: Mapping[int, Pose]
    via: Mapping[int, tuple[int, str]]  # robot -> (the robot it was localised from, "carnot" | "distances")


def localise(readings: Mapping[int, EventReading], lam: float, leader: int) -> Localisation:
    """Localise every robot reachable from the leader through robots that see each other.

    Robots are taken in rounds of hops from the leader; each from the already-localised
    neighbour with the shortest chain to the leader (then the lowest id), by eq. 8.1 when both
    see the event, else by the distances (when its neighbour sees the event and is nearer it).
    """
    r0 = readings[leader]
    if r0.event_bearing is None or r0.intensity <= 0.0:
        raise ValueError("the leader must sense and see the event")
    dist = {rid: distance_for(lam, r.intensity) for rid, r in readings.items() if r.intensity > 0.0}
    d0 = dist[leader]
    poses: dict[int, Pose] = {leader: Pose(0.0, 0.0, 0.0)}
    hops = {leader: 0}
    via: dict[int, tuple[int, str]] = {}
    grew = True
    while grew:
        grew = False
        found: dict[int, tuple[int, int, Pose, str]] = {}
        for i in sorted(dist):
            if i in poses:
                continue
            ri = readings[i]
            for j in sorted((j for j in ri.bearings if j in poses), key=lambda j: (hops[j], j)):
                rj = readings[j]
                if i not in rj.bearings or rj.event_bearing is None:
                    continue
                if ri.event_bearing is not None:
                    rel: Pose | None = pose_by_carnot(
                        dist[j], dist[i], rj.event_bearing, ri.event_bearing, rj.bearings[i], ri.bearings[j]
                    )
                    how = "carnot"
                else:
                    rel = pose_by_distances(
                        dist[j], dist[i], rj.event_bearing, rj.bearings[i], ri.bearings[j]
                    )
                    how = "distances"
                if rel is not None:
                    found[i] = (j, hops[j] + 1, compose(poses[j], rel), how)
                    break
        for i, (j, h, pose, how) in found.items():  # a round adds one hop everywhere at once
            poses[i], hops[i], via[i] = pose, h, (j, how)
            grew = True
    e0 = r0.event_bearing
    return Localisation(leader, (d0 * math.cos(e0), d0 * math.sin(e0)), poses, via)


def invert(p: Pose) -> Pose:
    """The pose of the outer frame seen from p's frame (compose(p, invert(p)) is the identity)."""
    c, s = math.cos(p.theta), math.sin(p.theta)
    return Pose(-(c * p.x + s * p.y), -(-s * p.x + c * p.y), _wrap(-p.theta))
