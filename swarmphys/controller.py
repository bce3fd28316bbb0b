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

import numpy as np
from scipy.spatial import cKDTree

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
    touched: tuple[int, ...] = ()  # ids of the robots it touched (a touched robot can be asked who it is)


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
        self._round_side: dict[tuple[int, int], int] = {}  # (robot, body it goes round) -> side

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
        touched: tuple[int, ...] = ()
        best, since = math.inf, 0
        for _ in range(limit):
            p = w.position(rid)
            dist = math.dist(p, target)
            if dist <= self.tolerance:
                status = "arrived"
                break
            v = self.robot.velocity_toward(p, target, w.dt)
            nxt = (p[0] + v[0] * w.dt, p[1] + v[1] * w.dt)
            if self.robot.fast:  # a step longer than the body: judge links where the swept step ends
                w.set_velocity(rid, *v)
                nxt = (p[0] + w.velocity(rid)[0] * w.dt, p[1] + w.velocity(rid)[1] * w.dt)
            held = [w.line_of_sight(nxt, q) and math.dist(nxt, q) < self.visibility for q in keep]
            if keep and not (all(held) if keep_all else any(held)):
                status = "sight"  # a link (keep_all) or the last link is about to break
                break
            w.set_velocity(rid, *v)
            press = w.pressed(rid)
            if press is not None and math.hypot(*w.velocity(rid)) < 0.05 * math.hypot(*v):
                status = press.kind  # pushing against something it already touches
                walls = (press.sensor,) if press.kind == "wall" else ()
                touched = (press.other,) if press.kind == "robot" else ()
                break
            if release is not None and math.dist(p, release) > 2.2 * self.robot.radius:
                w.set_passes_bases(rid, False)
                release = None
            w.step()
            self.hook()
            hits = [t for t in w.drain_touches() if t.robot == rid]
            if hits:
                walls = tuple(t.sensor for t in hits if t.kind == "wall")
                touched = tuple(t.other for t in hits if t.kind == "robot")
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
        return DriveResult(status, math.dist(start, w.position(rid)), walls, touched)

    def move_all(
        self,
        targets: Mapping[int, Point],
        release: Mapping[int, Point] | None = None,
        avoid: bool = False,
    ) -> dict[int, bool]:
        """Drive several robots at once to their targets (the push along a path); returns which
        arrived. A robot in `release` leaves its base station's collision group once clear of it.
        With `avoid`, a robot blocked head-on by a resting body goes round it (dead bodies)."""
        w = self.world
        active = dict(targets)
        for rid in active:
            w.set_driven(rid, True)
        release = dict(release or {})
        self._round_side.clear()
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
                if avoid:
                    self._command(rid, p, tgt, active)
                else:
                    w.set_velocity(rid, *self.robot.velocity_toward(p, tgt, w.dt))
                if rid in release and math.dist(p, release[rid]) > 2.2 * self.robot.radius:
                    w.set_passes_bases(rid, False)
                    del release[rid]
            if active:
                if self.robot.fast:
                    self._keep_apart(list(active))
                w.step()
                self.hook()
        for rid in active:
            w.set_driven(rid, False)
        for rid in release:
            if math.dist(w.position(rid), release[rid]) > 2.2 * self.robot.radius:
                w.set_passes_bases(rid, False)
        w.drain_touches()
        return arrived

    # -- going round bodies, keeping fast movers apart ---------------------------------------
    def _command(self, rid: int, p: Point, target: Point, movers: Mapping[int, Point] | None) -> None:
        """Velocity toward target; with `movers` given, a robot stopped head-on by a body that is
        not moving itself turns along that body's tangent, toward the target side (a resting or
        dead robot in the way is gone round, as a real robot steering on its touch sensors does)."""
        w = self.world
        v = self.robot.velocity_toward(p, target, w.dt)
        w.set_velocity(rid, *v)
        if movers is None:
            return
        press = w.pressed(rid)
        want = math.hypot(*v)
        if press is None or press.kind != "robot" or press.other in movers:
            return
        if math.hypot(*w.velocity(rid)) >= 0.5 * want:
            return
        c = w.position(press.other)
        nx, ny, _ = _unit(c, p)
        tx, ty = -ny, nx
        side = self._round_side.get((rid, press.other))
        if side is None:  # keep the side first chosen: no dithering in front of the body
            side = 1 if tx * (target[0] - p[0]) + ty * (target[1] - p[1]) >= 0 else -1
            self._round_side[(rid, press.other)] = side
        w.set_velocity(rid, side * tx * want, side * ty * want)

    def _keep_apart(self, movers: list[int]) -> None:
        """Fast regime (a step longer than the body): cut the velocities of two movers whose
        straight motions this step would bring them closer than 2R (a swept query only sees
        the other mover where it stands, so two fast movers could otherwise pass through
        each other)."""
        if len(movers) < 2:
            return
        w = self.world
        dt, two_r = w.dt, 2.0 * self.robot.radius
        pos = np.array([w.position(r) for r in movers])
        disp = np.array([w.velocity(r) for r in movers]) * dt
        reach = two_r + 2.0 * self.robot.max_speed(dt) * dt
        scale = np.ones(len(movers))
        for a, b in cKDTree(pos).query_pairs(reach, output_type="ndarray"):
            dp, dv = pos[b] - pos[a], disp[b] - disp[a]
            qa, qb, qc = float(dv @ dv), 2.0 * float(dp @ dv), float(dp @ dp) - two_r * two_r
            if qa <= 0.0 or qb >= 0.0:  # not approaching
                continue
            if qc <= 0.0:
                t = 0.0  # already touching and closing in
            else:
                disc = qb * qb - 4.0 * qa * qc
                if disc < 0.0:
                    continue
                t = (-qb - math.sqrt(disc)) / (2.0 * qa)
                if t >= 1.0:
                    continue
            scale[a], scale[b] = min(scale[a], t), min(scale[b], t)
        for k in np.flatnonzero(scale < 1.0):
            vx, vy = disp[k] / dt * scale[k]
            w.set_velocity(movers[k], float(vx), float(vy))

    def drive_route(self, rid: int, route: list[Point], near: float) -> bool:
        """Drive one robot through `route` (waypoints that may be other robots' places) to its
        last point, going round the bodies in the way; a waypoint counts as passed within `near`
        of it. Returns whether it reached the last point (a robot driving home, 8.1.3)."""
        w = self.world
        w.set_driven(rid, True)
        self._round_side.clear()
        reached = False
        for k, point in enumerate(route):
            last = k == len(route) - 1
            tol = self.tolerance if last else max(near, 2.5 * self.robot.radius)
            best, since = math.inf, 0
            for _ in range(self._step_budget(w.position(rid), point)):
                p = w.position(rid)
                dist = math.dist(p, point)
                if dist <= tol:
                    reached = last
                    break
                if dist < best - 0.05 * self.robot.radius:
                    best, since = dist, 0
                elif (since := since + 1) > 60:
                    break
                self._command(rid, p, point, {})
                w.step()
                self.hook()
        w.set_driven(rid, False)
        w.drain_touches()
        return reached

    def _step_budget(self, a: Point, b: Point) -> int:
        per_step = self.robot.max_speed(self.world.dt) * self.world.dt
        return int(3 * math.dist(a, b) / per_step) + 60
