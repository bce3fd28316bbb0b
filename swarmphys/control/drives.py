"""The motion layer: realises the planner's bearing-defined drives as physical moves.

It stands in for the bearing-based visual-homing controller of 7.2.2 (which the thesis
assumes always converges): given a goal the robots define by bearings, it computes where
that goal is in the world and drives the body there through the physics step. Walls and
bodies stop it; touch sensors report; it returns what the robot itself can tell.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from swarmphys.algorithms.placement import ApexDrive, BisectorDrive, Drive, RayDrive, RaysMeet
from swarmphys.bodies.disc import DiscRobot
from swarmphys.world.physics import World

__all__ = ["CONVEX_TURN", "GIVE_UP", "Controller", "DriveResult"]

# A wall follower has gone round an obstacle (a pillar's corner, the mouth of a side corridor or
# a door) once the wall it follows has turned away from it by this much.
CONVEX_TURN = math.pi / 3
# ... and one that has got this much (times r_v) farther from its goal than where it stalled
# gives up: the wall leads away.
GIVE_UP = 0.3

Point = tuple[float, float]
StepHook = Callable[[], None]


@dataclass(frozen=True)
class DriveResult:
    status: str  # arrived | wall | robot | sight | stuck (see Controller.test_drive)
    travelled: float  # straight-line displacement from the start (odometry)
    wall_sensors: tuple[int, ...]  # indices of touch sensors that hit a wall
    touched: tuple[int, ...] = ()  # ids of the robots it touched (a touched robot can be asked who it is)
    walled: bool = False  # a wall deflected or held the robot on the way (wall_drive)
    stalled: bool = False  # a wall held it short of its goal: it stopped progressing against it
    rounded: bool = False  # after stalling it followed the wall and got closer to the goal (Bug2)
    path: tuple[Point, ...] = ()  # where it went (wall_drive): start, a point every R, the end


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
        self.give_up = GIVE_UP * visibility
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

    def wall_drive(
        self,
        rid: int,
        target: Point,
        keep: list[Point],
        release: Point | None = None,
        hand: int = 0,
        max_steps: int | None = None,
        give_up: float | None = None,
        inert: Collection[int] = (),
    ) -> DriveResult:
        """Drive one robot toward target, sliding along the walls it touches; stop at a robot
        contact, on arrival, when its last link to the `keep` points is about to break, or when
        it stops progressing.

        A wall that holds it short of its goal (it stalls) ends the drive when hand is 0;
        otherwise the robot follows that wall, a bug algorithm (after Bug2, Lumelsky and
        Stepanov 1987): once the wall has turned away by CONVEX_TURN (it `rounded` a corner of
        the obstacle) and the robot is closer to its goal than where it stalled, it heads for the
        goal again. When the wall leads it GIVE_UP r_v farther from its goal than where it
        stalled, or it is wedged, it follows the wall the other way round, back past where it
        stalled, and gives up there too. hand +1 starts in the direction the wall deflected it
        (counter-clockwise round the obstacle when it hit head-on), -1 the other way. A real
        robot does this with its ring of touch sensors and odometry; no map is involved. The
        `keep` links only say where it came from: it goes on while any robot (or keep slot)
        still sees it; `inert` robots (dead bodies, 8.1.4) answer nobody and hold no link. It
        backs off a neck narrower than itself. The path is recorded so that a rejected drive can
        be retraced (`retrace`).
        """
        w = self.world
        R = self.robot.radius
        start = w.position(rid)
        w.set_driven(rid, True)
        w.drain_touches()
        limit = max_steps or self._step_budget(start, target) * (6 if hand else 1)
        far = self.give_up if give_up is None else give_up
        speed = self.robot.max_speed(w.dt)
        status = "stuck"
        touched = stalled = rounded = following = False
        bumped: tuple[int, ...] = ()  # the robots it touched
        best, since, stall_d, turned = math.inf, 0, math.inf, 0.0
        turns, armed = 1, True  # once the other way round, from where it gave up
        normal: tuple[float, float] | None = None
        first: Point | None = None  # where it first touched a wall
        anchor: Point | None = None  # a robot (or keep slot) it is linked to
        path = [start]
        for _ in range(limit):
            p = w.position(rid)
            if touched and math.dist(p, path[-1]) > R:
                path.append(p)  # a way point to retrace
            dist = math.dist(p, target)
            if dist <= self.tolerance:
                status = "arrived"
                break
            v = self.robot.velocity_toward(p, target, w.dt)
            if following and dist < stall_d - R and turned >= CONVEX_TURN:
                following, rounded, best, since = False, True, dist, 0  # leave the wall (Bug2)
            if following:
                n = w.wall_normal(rid, margin=0.5) or normal
                assert n is not None and normal is not None
                turned += hand * math.atan2(
                    normal[0] * n[1] - normal[1] * n[0], normal[0] * n[0] + normal[1] * n[1]
                )
                normal = n
                t = (-normal[1] * hand, normal[0] * hand)  # along the wall
                v = (speed * (t[0] - 0.5 * normal[0]), speed * (t[1] - 0.5 * normal[1]))
                scale = speed / math.hypot(*v)
                v = (v[0] * scale, v[1] * scale)
            w.set_velocity(rid, *v)
            cut = w.velocity(rid)  # what the walls and bodies it touches let it do this step
            nxt = (p[0] + cut[0] * w.dt, p[1] + cut[1] * w.dt)
            anchor = self._linked(rid, nxt, anchor, keep, inert)
            if keep and anchor is None:
                status = "sight"  # its last link is about to break
                break
            press = w.pressed(rid)
            blocked = math.hypot(*cut) < 0.05 * math.hypot(*v)
            if press is not None and press.kind == "robot" and blocked:
                status, bumped = "robot", (press.other,)  # pushing against a robot it already touches
                break
            if press is not None:
                touched, first = True, first or p
            if release is not None and math.dist(p, release) > 2.2 * R:
                w.set_passes_bases(rid, False)
                release = None
            w.step()
            self.hook()
            hits = [t for t in w.drain_touches() if t.robot == rid]
            if any(h.kind == "robot" for h in hits):
                status = "arrived" if math.dist(w.position(rid), target) <= 0.25 * R else "robot"
                bumped = tuple(h.other for h in hits if h.kind == "robot")
                break
            if hits:
                touched, first = True, first or w.position(rid)
            if touched and w.squeezed(rid):
                w.move_back(rid, p)  # a neck narrower than the robot: back off, do not squeeze in
                break
            moved = math.dist(w.position(rid), p)
            if following:
                since = since + 1 if moved < 0.02 * R else 0
                armed = armed or dist < stall_d + R  # (back) near where it stalled
                if since > 15 or (armed and dist > stall_d + far):
                    if turns == 0:
                        break  # wedged, or the wall leads away from the goal, both ways round
                    turns, hand, since, turned, armed = turns - 1, -hand, 0, 0.0, False  # the other way
                continue
            if dist < best - 0.05 * R:
                best, since = dist, 0
            else:
                since += 1
            if since > 15 or (blocked and press is not None):
                stalled = touched
                if hand == 0 or not touched:
                    break
                following, stall_d, since, turned = True, dist, 0, 0.0
                n = w.wall_normal(rid, margin=0.5)
                if n is None:
                    break
                normal = n
                here = w.position(rid)
                slid = (here[0] - first[0], here[1] - first[1]) if first else (0.0, 0.0)
                if -n[1] * slid[0] + n[0] * slid[1] < 0.0:  # it slid clockwise round the obstacle
                    hand = -hand
        w.set_driven(rid, False)
        path.append(w.position(rid))
        walls = tuple(sorted({t.sensor for t in w.touching_walls(rid)}))
        return DriveResult(
            status, math.dist(start, w.position(rid)), walls, bumped, touched, stalled, rounded, tuple(path)
        )

    def _linked(
        self, rid: int, p: Point, anchor: Point | None, keep: list[Point], inert: Collection[int] = ()
    ) -> Point | None:
        """A keep slot or another robot (not an `inert` one) that would still see a robot at p
        (the one it saw last if it still does); None when no link would hold."""

        def holds(q: Point) -> bool:
            return math.dist(p, q) < self.visibility and self.world.line_of_sight(p, q)

        if anchor is not None and holds(anchor):
            return anchor
        for q in keep:
            if holds(q):
                return q
        w = self.world
        for o in sorted(w.robots_within(p, self.visibility)):
            if o != rid and o not in inert and holds(w.position(o)):
                return w.position(o)
        return None

    def retrace(self, rid: int, path: tuple[Point, ...]) -> bool:
        """Drive back along a recorded path (odometry) to its first point, cutting straight to
        the earliest way point no wall stands between; True if it got there."""
        w = self.world
        k = len(path) - 1
        while k > 0:
            here = w.position(rid)
            k = next((j for j in range(k) if w.clear_path(rid, here, path[j])), k - 1)
            if (
                not self.move_all({rid: path[k]})[rid]
                and math.dist(w.position(rid), path[k]) > self.robot.radius
            ):
                return False
        return True

    def drive_round(self, rid: int, target: Point) -> bool:
        """Drive rid to target, following the walls that hold it there (both ways round); back
        where it started if it does not get there. True if it got there."""
        res = self.wall_drive(rid, target, [], hand=1, give_up=self.visibility)
        if res.status == "arrived":
            return True
        self.retrace(rid, res.path)
        return False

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
