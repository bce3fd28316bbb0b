"""The motion layer: realises the planner's bearing-defined drives as physical moves.

It stands in for the bearing-based visual-homing controller of 7.2.2 (which the thesis
assumes always converges): given a goal the robots define by bearings, it computes where
that goal is in the world and drives the body there through the physics step. Walls and
bodies stop it; touch sensors report; it returns what the robot itself can tell.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from .algorithms.placement import ApexDrive, BisectorDrive, Drive, RayDrive, RaysMeet
from .bodies.disc import DiscRobot
from .world import World

__all__ = ["Controller", "DriveResult"]

Point = tuple[float, float]
StepHook = Callable[[], None]


@dataclass(frozen=True)
class DriveResult:
    status: str  # arrived | wall | robot | sight | stuck (see Controller.test_drive)
    travelled: float  # straight-line displacement from the start (odometry)
    wall_sensors: tuple[int, ...]  # indices of touch sensors that hit a wall


def _unit(a: Point, b: Point) -> tuple[float, float, float]:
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


class Controller:
    """Drives disc robots in a World toward goals. `reach` = margin * r_v is where a link is
    "about to break": the goals of the test drives of 8.1.4 are placed there, and a drive also
    stops early if a link it must keep would lose line of sight or exceed r_v on the way."""

    def __init__(
        self,
        world: World,
        robot: DiscRobot,
        visibility: float,
        margin: float = 0.97,
        hook: StepHook | None = None,
    ) -> None:
        self.world = world
        self.robot = robot
        self.visibility = visibility
        self.reach = margin * visibility
        self.hook = hook or (lambda: None)
        self.tolerance = 0.02 * robot.radius

    # -- goals ------------------------------------------------------------------------------
    def goal(self, drive: Drive, where: Mapping[int, Point], heading: Mapping[int, float]) -> Point:
        """World point of a bearing-defined drive; `where`/`heading` give each slot's true pose."""
        if isinstance(drive, ApexDrive):
            pi, pj = where[drive.i], where[drive.j]
            ux, uy, d = _unit(pi, pj)
            h = math.sqrt(max(self.reach**2 - (d / 2) ** 2, 0.0))
            nx, ny = -uy * drive.side, ux * drive.side  # left normal of i->j, times side
            return ((pi[0] + pj[0]) / 2 + h * nx, (pi[1] + pj[1]) / 2 + h * ny)
        if isinstance(drive, BisectorDrive):
            pi, pj, pk = where[drive.i], where[drive.j], where[drive.k]
            aj = math.atan2(pj[1] - pi[1], pj[0] - pi[0])
            ak = math.atan2(pk[1] - pi[1], pk[0] - pi[0])
            wedge = ((ak - aj) if drive.side > 0 else (aj - ak)) % (2 * math.pi)
            a = aj + drive.side * wedge / 2
            u = (math.cos(a), math.sin(a))
            t = min(self.reach, _ray_limit(pi, u, pj, self.reach), _ray_limit(pi, u, pk, self.reach))
            return (pi[0] + t * u[0], pi[1] + t * u[1])
        if isinstance(drive, RayDrive):
            pi = where[drive.i]
            a = heading[drive.i] + drive.bearing
            return (pi[0] + self.reach * math.cos(a), pi[1] + self.reach * math.sin(a))
        if isinstance(drive, RaysMeet):
            return self._rays_meet(drive, where, heading)
        raise TypeError(drive)

    def _rays_meet(self, drive: RaysMeet, where: Mapping[int, Point], heading: Mapping[int, float]) -> Point:
        pi, pj = where[drive.i], where[drive.j]
        ai, aj = heading[drive.i] + drive.bearing_i, heading[drive.j] + drive.bearing_j
        ui, uj = (math.cos(ai), math.sin(ai)), (math.cos(aj), math.sin(aj))
        den = ui[0] * uj[1] - ui[1] * uj[0]
        if abs(den) > 1e-9:
            rx, ry = pj[0] - pi[0], pj[1] - pi[1]
            t = (rx * uj[1] - ry * uj[0]) / den
            s = (rx * ui[1] - ry * ui[0]) / den
            if 0 < t < self.visibility and 0 < s < self.visibility:
                return (pi[0] + t * ui[0], pi[1] + t * ui[1])
        d = math.dist(pi, pj)  # rays do not meet ahead: the equilateral apex on the edge
        return (pi[0] + d * ui[0], pi[1] + d * ui[1])

    # -- driving ------------------------------------------------------------------------------
    def test_drive(
        self,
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
        w = self.world
        start = w.position(rid)
        w.set_driven(rid, True)
        w.drain_touches()
        limit = max_steps or self._step_budget(start, target)
        status = "stuck"
        walls: tuple[int, ...] = ()
        best, since = math.inf, 0
        for _ in range(limit):
            p = w.position(rid)
            dist = math.dist(p, target)
            if dist <= self.tolerance:
                status = "arrived"
                break
            v = self.robot.velocity_toward(p, target, w.dt)
            nxt = (p[0] + v[0] * w.dt, p[1] + v[1] * w.dt)
            held = [w.line_of_sight(nxt, q) and math.dist(nxt, q) < self.visibility for q in keep]
            if keep and not (all(held) if keep_all else any(held)):
                status = "sight"  # a link (keep_all) or the last link is about to break
                break
            w.set_velocity(rid, *v)
            press = w.pressed(rid)
            if press is not None and math.hypot(*w.velocity(rid)) < 0.05 * math.hypot(*v):
                status = press.kind  # pushing against something it already touches
                walls = (press.sensor,) if press.kind == "wall" else ()
                break
            if release is not None and math.dist(p, release) > 2.2 * self.robot.radius:
                w.set_passes_bases(rid, False)
                release = None
            w.step()
            self.hook()
            hits = [t for t in w.drain_touches() if t.robot == rid]
            if hits:
                walls = tuple(t.sensor for t in hits if t.kind == "wall")
                if math.dist(w.position(rid), target) <= 0.25 * self.robot.radius:
                    status = "arrived"  # touched something just as it reached its goal
                else:
                    status = "wall" if walls else "robot"
                break
            if dist < best - 0.05 * self.robot.radius:
                best, since = dist, 0
            elif (since := since + 1) > 15:
                break
        w.set_driven(rid, False)
        resting = tuple(t.sensor for t in w.touching_walls(rid))
        walls = tuple(sorted(set(walls) | set(resting)))
        return DriveResult(status, math.dist(start, w.position(rid)), walls)

    def move_all(
        self, targets: Mapping[int, Point], release: Mapping[int, Point] | None = None
    ) -> dict[int, bool]:
        """Drive several robots at once to their targets (the push along a path); returns which
        arrived. A robot in `release` leaves its base station's collision group once clear of it."""
        w = self.world
        active = dict(targets)
        for rid in active:
            w.set_driven(rid, True)
        release = dict(release or {})
        arrived = {rid: False for rid in targets}
        progress = {rid: (math.inf, 0) for rid in targets}
        budget = max((self._step_budget(w.position(r), t) for r, t in targets.items()), default=0)
        for _ in range(budget):
            if not active:
                break
            for rid, tgt in list(active.items()):
                p = w.position(rid)
                dist = math.dist(p, tgt)
                best, since = progress[rid]
                if dist < best - 0.05 * self.robot.radius:
                    progress[rid] = (dist, 0)
                else:
                    progress[rid] = (best, since + 1)
                if dist <= self.tolerance or since > 30:
                    arrived[rid] = dist <= self.tolerance
                    w.set_driven(rid, False)
                    del active[rid]
                    continue
                w.set_velocity(rid, *self.robot.velocity_toward(p, tgt, w.dt))
                if rid in release and math.dist(p, release[rid]) > 2.2 * self.robot.radius:
                    w.set_passes_bases(rid, False)
                    del release[rid]
            if active:
                w.step()
                self.hook()
        for rid in active:
            w.set_driven(rid, False)
        for rid in release:
            if math.dist(w.position(rid), release[rid]) > 2.2 * self.robot.radius:
                w.set_passes_bases(rid, False)
        w.drain_touches()
        return arrived

    def _step_budget(self, a: Point, b: Point) -> int:
        per_step = self.robot.max_speed(self.world.dt) * self.world.dt
        return int(3 * math.dist(a, b) / per_step) + 60
