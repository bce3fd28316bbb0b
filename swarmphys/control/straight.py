"""The test drive of 8.1.4: one robot driven straight at its goal until something stops it."""

from __future__ import annotations

import math

from swarmphys.control.mover import Mover
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.control.rules import BLOCKED, STALL_STEPS, TOUCH_ARRIVAL, Progress

__all__ = ["drive_straight"]

Point = tuple[float, float]


def _links_hold(m: Mover, p: Point, keep: list[Point], keep_all: bool) -> bool:
    """Would a robot at p keep its links to the `keep` points (all of them, or at least one)?"""
    held = [m.world.line_of_sight(p, q) and math.dist(p, q) < m.visibility for q in keep]
    return not keep or (all(held) if keep_all else any(held))


def drive_straight(
    m: Mover,
    rid: int,
    target: Point,
    keep: list[Point],
    release: Point | None = None,
    max_steps: int | None = None,
    keep_all: bool = False,
) -> DriveResult:
    """Drive one robot straight to target; stop at the first wall or robot contact, when its
    last link to the `keep` points is about to break, or when it stops progressing.

    Losing one of two links is not a stop: a wall corner hides one end of the edge, and the
    region behind the corner is exactly where a robot is needed (the other link holds it).
    `keep_all` stops at the first link lost instead, as the thesis's test drive does (8.1.4).
    """
    w = m.world
    start = w.position(rid)
    w.set_driven(rid, True)
    w.drain_touches()
    limit = max_steps or m.step_budget(start, target)
    status = DriveStatus.STUCK
    walls: tuple[int, ...] = ()
    touched: tuple[int, ...] = ()
    progress = Progress(m.robot.radius)
    for _ in range(limit):
        p = w.position(rid)
        dist = math.dist(p, target)
        if dist <= m.tolerance:
            status = DriveStatus.ARRIVED
            break
        v = m.robot.velocity_toward(p, target, w.dt)
        nxt = (p[0] + v[0] * w.dt, p[1] + v[1] * w.dt)
        if m.robot.fast:  # a step longer than the body: judge links where the swept step ends
            w.set_velocity(rid, *v)
            nxt = (p[0] + w.velocity(rid)[0] * w.dt, p[1] + w.velocity(rid)[1] * w.dt)
        if not _links_hold(m, nxt, keep, keep_all):
            status = DriveStatus.SIGHT  # a link (keep_all) or the last link is about to break
            break
        w.set_velocity(rid, *v)
        press = w.pressed(rid)
        if press is not None and math.hypot(*w.velocity(rid)) < BLOCKED * math.hypot(*v):
            status = DriveStatus(press.kind)  # pushing against something it already touches
            walls = (press.sensor,) if press.kind == "wall" else ()
            touched = (press.other,) if press.kind == "robot" else ()
            break
        if release is not None and m.release(rid, p, release):
            release = None
        m.step()
        hits = [t for t in w.drain_touches() if t.robot == rid]
        if hits:
            walls = tuple(t.sensor for t in hits if t.kind == "wall")
            touched = tuple(t.other for t in hits if t.kind == "robot")
            if math.dist(w.position(rid), target) <= TOUCH_ARRIVAL * m.robot.radius:
                status = DriveStatus.ARRIVED  # touched something just as it reached its goal
            else:
                status = DriveStatus.WALL if walls else DriveStatus.ROBOT
            break
        progress.update(dist)
        if progress.stalled(STALL_STEPS):
            break
    w.set_driven(rid, False)
    resting = tuple(t.sensor for t in w.touching_walls(rid))
    walls = tuple(sorted(set(walls) | set(resting)))
    return DriveResult(status, math.dist(start, w.position(rid)), walls, touched)
