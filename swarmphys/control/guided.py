"""The test drives of 8.1.4 steered by what the driver senses (the homing motion): a drive the
planner defines by bearings ("on the bisector of i and j where the links are about to break",
"along a ray until sight is lost") becomes a direction in the driver's own frame, corrected by
the bearings it sees on the way, and a stop on a sensed event: odometry has gone the reach, a
robot whose link defines the goal vanishes from view (then it backs off by odometry to where
that link was about to break), the bearing of the other end crosses its ray, a touch.

`Brief` is the drive as the driver knows it at its start, in its own frame; `brief_for` builds
it from the planner's drive and bearings only. No position of any body is read here.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Literal

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.homing import unit
from swarmphys.algorithms.placement import ApexDrive, BisectorDrive, Drive, RayDrive, RaysMeet
from swarmphys.control.homing import Homing
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.control.rules import BLOCKED, STALL_STEPS, TOUCH_ARRIVAL, Progress

__all__ = ["FRAME", "Brief", "brief_for", "guided_drive", "triangulate"]

Vector = tuple[float, float]
Kind = Literal["ray", "anchor_ray", "apex", "rays"]
View = Mapping[int, float]  # robot id -> bearing, in the driver's frame

FRAME = -1  # the key under which a message carries the sender's frame rotation
# Two sight lines to a landmark that cross at less than this tell nothing of its distance (rad).
_SPREAD = math.radians(2.0)


@dataclass(frozen=True)
class Brief:
    """A test drive in the driver's own frame. `direction`: the bearing it drives along (ray,
    anchor_ray, rays, isosceles) or of the other end at the start (apex); `other`: the robot at
    the other end (apex, rays, isosceles) or at the ray's start (anchor_ray); `other_ray`: the
    other end's ray (rays) or the base angle at which it stops (isosceles); `side`: the apex's
    side; `limits`: robots whose vanishing is the goal; `keep`: robots whose links must hold;
    `keep_start`: its own start is a place it must keep a link to (odometry says it does while
    it is within r_v of it); `stop_at`: the odometry distance that is the goal (None: an event)."""

    kind: Kind
    direction: float
    other: int | None = None
    other_ray: float = 0.0
    side: int = 1
    limits: tuple[int, ...] = ()
    keep: tuple[int, ...] = ()
    keep_start: bool = False
    stop_at: float | None = None
    watch: tuple[int, ...] = field(default=())


def _watch(b: Brief) -> Brief:
    ids = {*b.limits, *b.keep, *(() if b.other is None else (b.other,))}
    return replace(b, watch=tuple(sorted(ids)))


def brief_for(
    drive: Drive,
    role: int,
    driver: int,
    robot_of: Mapping[int, int],
    own: View,
    message: Callable[[int], View],
    keep: tuple[int, ...],
    reach: float,
) -> Brief:
    """The Brief of a planner's drive for `driver`, whose start is slot `role` (its own view
    `own`). `message(robot)` is what another robot sends: its view turned into the driver's frame
    by their mutual bearings (`algorithms.homing.frame_rotation`), with its frame's rotation
    under the key FRAME. `robot_of` maps the drive's slots to the robots standing there at the
    start (the driver's slot to the driver, or to the base robot it leaves from); `keep` are the
    drive's keep slots."""
    stays = {s: r for s, r in robot_of.items() if r != driver}  # robots that stand while it drives
    keep_r = tuple(stays[s] for s in keep if s in stays and s != role)
    keep_start = role in keep
    if isinstance(drive, RayDrive):  # from i along its bearing: the goal is the reach away
        return _watch(Brief("ray", drive.bearing, stop_at=reach, keep=keep_r, keep_start=keep_start))
    if isinstance(drive, ApexDrive):
        other = robot_of[drive.j if role == drive.i else drive.i]
        sign = drive.side if role == drive.i else -drive.side
        return _watch(
            Brief("apex", own[other], other, side=sign, stop_at=reach, keep=keep_r, keep_start=keep_start)
        )
    if isinstance(drive, BisectorDrive):
        view = own if role == drive.i else message(robot_of[drive.i])
        bj, bk = view[robot_of[drive.j]], view[robot_of[drive.k]]
        wedge = ((bk - bj) if drive.side > 0 else (bj - bk)) % (2 * math.pi)
        a = wrap_angle(bj + drive.side * wedge / 2)
        limits = tuple(stays[s] for s in (drive.i, drive.j, drive.k) if s != role and s in stays)
        if role == drive.i:
            return _watch(Brief("ray", a, limits=limits, stop_at=reach, keep=keep_r, keep_start=keep_start))
        return _watch(
            Brief(
                "anchor_ray",
                a,
                robot_of[drive.i],
                limits=limits,
                stop_at=reach,
                keep=keep_r,
                keep_start=keep_start,
            )
        )
    if isinstance(drive, RaysMeet):
        mine, theirs = (
            (drive.bearing_i, drive.bearing_j) if role == drive.i else (drive.bearing_j, drive.bearing_i)
        )
        other = robot_of[drive.j if role == drive.i else drive.i]
        w = wrap_angle(theirs + message(other)[FRAME])
        return _watch(Brief("rays", mine, other, w, keep=keep_r, keep_start=keep_start))
    raise TypeError(drive)


def triangulate(b0: float, b1: float, d: Vector, spread: float = _SPREAD) -> Vector | None:
    """Where a landmark stands in the odometry frame (its start S at the origin): seen at bearing
    b0 from S and at b1 from here, d = S -> here by odometry. None while the two sight lines
    cross at less than `spread` (the baseline is too short for the bearings to tell)."""
    u0, u1 = unit(b0), unit(b1)
    det = u1[0] * u0[1] - u0[0] * u1[1]
    if abs(det) < math.sin(spread):
        return None
    r = (u1[0] * d[1] - d[0] * u1[1]) / det
    return (r * u0[0], r * u0[1]) if r > 0.0 else None


def _ray_limit(origin: Vector, u: Vector, centre: Vector, radius: float) -> float:
    """Largest t >= 0 with |origin + t u - centre| <= radius (0 if never)."""
    fx, fy = origin[0] - centre[0], origin[1] - centre[1]
    bq = fx * u[0] + fy * u[1]
    disc = bq * bq - (fx * fx + fy * fy - radius * radius)
    return max(0.0, -bq + math.sqrt(disc)) if disc >= 0 else 0.0


class _Guide:
    """One drive's estimates, in its odometry frame: where each landmark it watches stands
    (triangulated from the bearing it had at the start and the one it has now; until the
    baseline tells, a link's nominal length `leg` along the start bearing)."""

    def __init__(self, b: Brief, start: View, leg: float, limit: float) -> None:
        self.b, self.start, self.leg, self.limit = b, start, leg, limit
        self._sums: dict[int, tuple[float, float, float]] = {}
        self.at: dict[int, Vector] = {k: (leg * math.cos(a), leg * math.sin(a)) for k, a in start.items()}

    def update(self, seen: View, d: Vector) -> None:
        """Add this step's sightings: each landmark's place is the mean of its triangulations,
        weighted by sin^2 of the angle its two sight lines cross at (bearing noise moves a
        triangulation by about its error over that sine, so wide angles count most)."""
        for k, a in seen.items():
            if k in self.start:
                x = triangulate(self.start[k], a, d)
                if x is not None:
                    wgt = math.sin(a - self.start[k]) ** 2
                    sx, sy, sw = self._sums.get(k, (0.0, 0.0, 0.0))
                    self._sums[k] = (sx + wgt * x[0], sy + wgt * x[1], sw + wgt)
                    sx, sy, sw = self._sums[k]
                    self.at[k] = (sx / sw, sy / sw)

    def target(self) -> Vector:
        """The goal in the odometry frame (the rule of the Brief's kind)."""
        b, leg = self.b, self.leg
        u = unit(b.direction)
        if b.kind == "apex":
            o = self.at.get(b.other or 0, (leg * u[0], leg * u[1]))
            so = math.hypot(*o)
            alpha = math.acos(max(-1.0, min(1.0, so / (2.0 * leg))))
            a = math.atan2(o[1], o[0]) + b.side * alpha
            return (leg * math.cos(a), leg * math.sin(a))
        origin: Vector = (0.0, 0.0)
        t = leg
        if b.kind == "anchor_ray":
            origin = self.at.get(b.other or 0, origin)
            t = min(t, _ray_limit(origin, u, (0.0, 0.0), leg))  # its own start is a limit too
        if b.kind == "rays":  # where the rays meet ahead of both within r_v, else the equilateral apex
            o = self.at.get(b.other or 0, (leg * u[0], leg * u[1]))
            t = math.hypot(*o)
            w = unit(b.other_ray)
            den = u[0] * w[1] - u[1] * w[0]
            if abs(den) > 1e-9:
                ti = (o[0] * w[1] - o[1] * w[0]) / den
                si = (o[0] * u[1] - o[1] * u[0]) / den
                if 0 < ti < self.limit and 0 < si < self.limit:
                    t = ti
        for k in b.limits:
            if k in self.at:
                t = min(t, _ray_limit(origin, u, self.at[k], leg))
        return (origin[0] + t * u[0], origin[1] + t * u[1])


def _links_hold(h: Homing, b: Brief, seen: View, d: Vector, keep_all: bool) -> bool:
    """Do the links it must keep hold (all, or at least one)? Its own start by odometry."""
    held = [k in seen for k in b.keep]
    if b.keep_start:
        held.append(math.hypot(*d) < h.visibility)
    return not held or (all(held) if keep_all else any(held))


def guided_drive(
    h: Homing,
    rid: int,
    b: Brief,
    start: View,
    keep_all: bool,
    leaving: bool,
    max_steps: int | None = None,
) -> DriveResult:
    """Drive rid toward the Brief's goal, re-solved each step from the bearings it sees and its
    odometry (`start`: its view where it set off), until it gets there, a touch, a link it must
    keep about to break, or no progress. Returns what the robot can tell (odometry)."""
    w, odo, R = h.world, h.odometry, h.robot.radius
    w.set_driven(rid, True)
    w.drain_touches()
    odo.start(rid)
    status = DriveStatus.STUCK
    walls: tuple[int, ...] = ()
    touched: tuple[int, ...] = ()
    progress = Progress(R)
    guide = _Guide(b, {k: a for k, a in start.items() if k in b.watch}, h.reach, h.visibility)
    speed = h.robot.max_speed(w.dt)
    for _ in range(max_steps or h.budget(h.reach)):
        d = odo.displacement(rid)
        seen = h.camera.look(rid, b.watch).bearings
        guide.update(seen, d)
        t = guide.target()
        left = math.hypot(t[0] - d[0], t[1] - d[1])
        if left <= h.tolerance:
            status = DriveStatus.ARRIVED
            break
        if not _links_hold(h, b, seen, d, keep_all):
            status = DriveStatus.SIGHT
            break
        s = min(speed, left / w.dt)  # no overshoot
        v = ((t[0] - d[0]) / left * s, (t[1] - d[1]) / left * s)
        cut = h.motors.command(rid, *v)
        press = w.pressed(rid)
        if press is not None and math.hypot(*cut) < BLOCKED * s:
            status = DriveStatus(press.kind)
            walls = (press.sensor,) if press.kind == "wall" else ()
            touched = (press.other,) if press.kind == "robot" else ()
            break
        if leaving and h.release_by_odometry(rid):
            leaving = False
        h.step()
        odo.update(rid)
        hits = [e for e in w.drain_touches() if e.robot == rid]
        if hits:
            walls = tuple(e.sensor for e in hits if e.kind == "wall")
            touched = tuple(e.other for e in hits if e.kind == "robot")
            d = odo.displacement(rid)
            near = math.hypot(t[0] - d[0], t[1] - d[1]) <= TOUCH_ARRIVAL * R
            status = DriveStatus.ARRIVED if near else (DriveStatus.WALL if walls else DriveStatus.ROBOT)
            break
        progress.update(left)
        if progress.stalled(STALL_STEPS):
            break
    h.last_displacement[rid] = odo.displacement(rid)
    travelled = math.hypot(*odo.displacement(rid))
    if leaving:
        h.release_by_odometry(rid, force=True)
    odo.stop(rid)
    w.set_driven(rid, False)
    resting = tuple(e.sensor for e in w.touching_walls(rid))
    return DriveResult(status, travelled, tuple(sorted(set(walls) | set(resting))), touched)
