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
from dataclasses import dataclass, field
from typing import Literal

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.homing import unit
from swarmphys.algorithms.placement import ApexDrive, BisectorDrive, Drive, RayDrive, RaysMeet
from swarmphys.control.homing import Homing
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.control.rules import BLOCKED, STALL_STEPS, TOUCH_ARRIVAL, Progress

__all__ = ["FRAME", "Brief", "brief_for", "guided_drive"]

Vector = tuple[float, float]
Kind = Literal["ray", "anchor_ray", "apex", "rays", "isosceles"]
View = Mapping[int, float]  # robot id -> bearing, in the driver's frame

FRAME = -1  # the key under which a message carries the sender's frame rotation
_LATERAL = 3.0
_APEX_TOLERANCE = 1e-3  # (times the leg) an apex drive this close to its apex has arrived  # gain of the bearing correction that holds a drive on its ray or bisector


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
    return Brief(**{**b.__dict__, "watch": tuple(sorted(ids))})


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
    common = {"keep": keep_r, "keep_start": keep_start}
    if isinstance(drive, RayDrive):  # from i along its bearing: the goal is the reach away
        return _watch(Brief("ray", drive.bearing, stop_at=reach, **common))
    if isinstance(drive, ApexDrive):
        other = robot_of[drive.j if role == drive.i else drive.i]
        sign = drive.side if role == drive.i else -drive.side
        return _watch(Brief("apex", own[other], other, side=sign, stop_at=reach, **common))
    if isinstance(drive, BisectorDrive):
        view = own if role == drive.i else message(robot_of[drive.i])
        bj, bk = view[robot_of[drive.j]], view[robot_of[drive.k]]
        wedge = ((bk - bj) if drive.side > 0 else (bj - bk)) % (2 * math.pi)
        a = wrap_angle(bj + drive.side * wedge / 2)
        limits = tuple(stays[s] for s in (drive.i, drive.j, drive.k) if s != role and s in stays)
        if role == drive.i:
            return _watch(Brief("ray", a, limits=limits, stop_at=reach, **common))
        return _watch(Brief("anchor_ray", a, robot_of[drive.i], limits=limits, stop_at=reach, **common))
    if isinstance(drive, RaysMeet):
        mine, theirs = (drive.bearing_i, drive.bearing_j) if role == drive.i else (drive.bearing_j, drive.bearing_i)
        other = robot_of[drive.j if role == drive.i else drive.i]
        w = wrap_angle(theirs + message(other)[FRAME])
        b0 = own[other]
        gi = abs(wrap_angle(mine - b0))
        go = abs(wrap_angle(w - (b0 + math.pi)))
        if math.sin(mine - b0) * math.sin(w - b0) > 0.0 and gi + go < math.pi:
            return _watch(Brief("rays", mine, other, w, **common))
        return _watch(Brief("isosceles", mine, other, (math.pi - gi) / 2, **common))
    raise TypeError(drive)


def _direction(b: Brief, seen: View, d: Vector) -> Vector:
    """The unit direction of this step, in the driver's frame (d: odometry displacement)."""
    far = math.hypot(*d)
    if b.kind == "anchor_ray" and b.other in seen:  # hold the ray: see its start straight behind
        u = unit(b.direction)
        e = wrap_angle(seen[b.other] - (b.direction + math.pi))
        n = (-u[1], u[0])
        v = (u[0] - _LATERAL * math.sin(e) * n[0], u[1] - _LATERAL * math.sin(e) * n[1])
        return _norm(v)
    if b.kind == "apex":  # toward the apex, the triangle solved from bearings and odometry
        t = _apex_target(b, seen, d)
        return _norm((t[0] - d[0], t[1] - d[1]))
    return unit(b.direction)


def _norm(v: Vector) -> Vector:
    length = math.hypot(*v)
    return (v[0] / length, v[1] / length) if length > 0 else (1.0, 0.0)


def _apex_target(b: Brief, seen: View, d: Vector) -> Vector:
    """The apex in its odometry frame: the other end O was at bearing b.direction from its start S;
    from here it is at the bearing it sees now, and odometry gives S -> here: the law of sines
    gives |SO|, and the apex of legs `stop_at` on O's side b.side is at angle acos(|SO| / 2 leg)
    off S -> O. Before it has gone a step, or with O out of sight, |SO| is taken to be a leg
    (the equilateral apex: links at the edge of visibility)."""
    leg = b.stop_at or 0.0
    so = leg
    far = math.hypot(*d)
    if far > 1e-6 and b.other in seen:
        t0 = unit(b.direction)
        at_s = math.acos(max(-1.0, min(1.0, (d[0] * t0[0] + d[1] * t0[1]) / far)))
        uo = unit(seen[b.other])
        at_p = math.acos(max(-1.0, min(1.0, -(d[0] * uo[0] + d[1] * uo[1]) / far)))
        at_o = math.pi - at_s - at_p
        if at_o > 1e-3:
            so = far * math.sin(at_p) / math.sin(at_o)
    alpha = math.acos(max(-1.0, min(1.0, so / (2.0 * leg)))) if leg > 0 else math.pi / 3
    a = b.direction + b.side * alpha
    return (leg * math.cos(a), leg * math.sin(a))


def _left(b: Brief, d: Vector, seen: View) -> float:
    """What is left of an odometry goal (inf for a goal an event defines)."""
    if b.stop_at is None:
        return math.inf
    if b.kind == "apex":
        t = _apex_target(b, seen, d)
        return math.hypot(t[0] - d[0], t[1] - d[1])
    u = unit(b.direction)
    return max(b.stop_at - (d[0] * u[0] + d[1] * u[1]), 0.0)


def _arrived(b: Brief, seen: View, d: Vector, sign0: list[float]) -> bool:
    """Has it reached the goal the Brief's event defines?"""
    far = math.hypot(*d)
    if b.stop_at is not None:
        return _left(b, d, seen) <= (1e-9 if b.kind != "apex" else _APEX_TOLERANCE * b.stop_at)
    if b.other is None or b.other not in seen:
        return False
    uo = unit(seen[b.other])
    if b.kind == "rays":  # on the other end's ray: the bearing of the other end crosses it
        w = unit(b.other_ray)
        s = w[0] * -uo[1] - w[1] * -uo[0]  # cross(w, u(other -> here))
        if not sign0:
            sign0.append(s)
        return s * sign0[0] < 0.0
    if far < 1e-9:  # isosceles: the angle at it between its start and the other end
        return False
    back = (-d[0] / far, -d[1] / far)
    return math.acos(max(-1.0, min(1.0, back[0] * uo[0] + back[1] * uo[1]))) <= b.other_ray


def _links_hold(h: Homing, b: Brief, seen: View, d: Vector, keep_all: bool) -> bool:
    """Do the links it must keep hold (all, or at least one)? Its own start by odometry."""
    held = [k in seen for k in b.keep]
    if b.keep_start:
        held.append(math.hypot(*d) < h.visibility)
    return not held or (all(held) if keep_all else any(held))


def guided_drive(
    h: Homing, rid: int, b: Brief, keep_all: bool, leaving: bool, max_steps: int | None = None
) -> DriveResult:
    """Drive rid as the Brief says until its goal's event, a touch, a link it must keep about to
    break, or no progress. Returns what the robot can tell (odometry's displacement)."""
    w, odo, R = h.world, h.odometry, h.robot.radius
    w.set_driven(rid, True)
    w.drain_touches()
    odo.start(rid)
    status, walls, touched = DriveStatus.STUCK, (), ()
    progress, sign0 = Progress(R), []
    was_seen: set[int] = set()
    speed = h.robot.max_speed(w.dt)
    for _ in range(max_steps or h.budget(b.stop_at)):
        d = odo.displacement(rid)
        seen = h.camera.look(rid, b.watch).bearings
        gone = [k for k in b.limits if k in was_seen and k not in seen]
        was_seen |= seen.keys()
        if gone:  # a link that defines the goal broke: back off to where it was about to
            _back_off(h, rid, d)
            status = DriveStatus.ARRIVED
            break
        if _arrived(b, seen, d, sign0):
            status = DriveStatus.ARRIVED
            break
        if not _links_hold(h, b, seen, d, keep_all):
            status = DriveStatus.SIGHT
            break
        u = _direction(b, seen, d)
        s = min(speed, _left(b, d, seen) / w.dt)  # no overshoot of an odometry goal
        v = (u[0] * s, u[1] * s)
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
        hits = [t for t in w.drain_touches() if t.robot == rid]
        if hits:
            walls = tuple(t.sensor for t in hits if t.kind == "wall")
            touched = tuple(t.other for t in hits if t.kind == "robot")
            near = _left(b, odo.displacement(rid), seen) <= TOUCH_ARRIVAL * R
            status = DriveStatus.ARRIVED if near else (DriveStatus.WALL if walls else DriveStatus.ROBOT)
            break
        progress.update(-math.hypot(*odo.displacement(rid)))  # getting away from its start
        if progress.stalled(STALL_STEPS):
            break
    h.last_displacement[rid] = odo.displacement(rid)
    travelled = math.hypot(*odo.displacement(rid))
    if leaving:
        h.release_by_odometry(rid, force=True)
    odo.stop(rid)
    w.set_driven(rid, False)
    resting = tuple(t.sensor for t in w.touching_walls(rid))
    return DriveResult(status, travelled, tuple(sorted(set(walls) | set(resting))), touched)


def _back_off(h: Homing, rid: int, d: Vector) -> None:
    """Back off by odometry (1 - margin) r_v the way it came: the link that broke at r_v was about
    to break there (the goals of the test drives sit at margin * r_v)."""
    far = math.hypot(*d)
    if far < 1e-9:
        return
    back = (-d[0] / far, -d[1] / far)
    length = h.visibility - h.reach
    start = d
    speed = h.robot.max_speed(h.world.dt)
    for _ in range(int(3 * length / (speed * h.world.dt)) + 5):
        now = h.odometry.displacement(rid)
        left = length - math.hypot(now[0] - start[0], now[1] - start[1])
        if left <= h.tolerance:
            break
        s = min(speed, left / h.world.dt)
        cut = h.motors.command(rid, back[0] * s, back[1] * s)
        if math.hypot(*cut) < BLOCKED * s:
            break
        h.step()
        h.odometry.update(rid)
    h.world.drain_touches()
