"""The bearing-based visual-homing controller of 7.2.2, closed through the physics: each physics
step a moving robot looks at its landmarks through the camera, computes v = sum_j (u_j - u_j*)
in its own frame (`algorithms.homing`) and commands its wheels with it; walls and bodies stop
it, the touch ring reports.

What a mover knows of its goal is a `HomingGoal`: the bearings the robot that held the place
measured there, passed on by message and turned into the mover's frame by the pair's mutual
bearings; the bearing of that place from where the mover starts; and, for places the landmarks
do not fix (a file of robots in a corridor: every landmark on one line), the length of the way
as odometry last measured it. No position of any body is read here: the camera, the odometry
and the wheels (`world.sensing`) are the only way to the world.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.homing import MIN_SPREAD, determined, homing_velocity, spread, unit
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.mover import Mover, StepHook
from swarmphys.control.rules import BLOCKED, PUSH_STALL_STEPS, RELEASE_DISTANCE, Progress
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera, Motors, Odometry

__all__ = [
    "HOMING_GAIN_LENGTH",
    "HOMING_MAX_GAIN",
    "HOMING_TOLERANCE",
    "SEEK_PACE",
    "Homing",
    "HomingEnd",
    "HomingGoal",
]

Vector = tuple[float, float]

# Convergence: the homing robot has arrived when |sum_j (u_j - u_j*)| / n, about the bearing
# error of one landmark, is below this (times R / r_v): a landmark r_v away is then off by
# about this share of R. With bearing noise sigma it stops at 2 sigma / sqrt(n) instead, the
# size of the noise of that mean (it cannot tell a smaller error from the noise).
HOMING_TOLERANCE = 0.02
# The length (times r_v) that turns a bearing error into a step: a landmark this far off moves
# by the error times this length when the gain is 1 (the gain halves when an error grows).
HOMING_GAIN_LENGTH = 0.5
# The adaptive gain (7.2.2's "adaptive gain scaling"): it grows by a quarter each step the error
# falls, up to this, and halves each step it grows.
HOMING_MAX_GAIN = 4.0
# A robot that drives back until it sees a robot again goes at this share of its top speed (a
# tenth of R a step for a robot whose top speed is 0.8 R a step): it stops that close past
# where the link came back, not a whole step further, which in a file of links near r_v cost
# the next link (each mover then drove back for the one behind it, 0.2-0.3 m each, on gdc-3ne).
SEEK_PACE = 0.125


@dataclass(frozen=True)
class HomingGoal:
    """A mover's goal in its own frame: desired bearings of landmarks (robot id -> rad), the
    bearing of the goal from its start, the length of the way by memory (None: unknown, the
    nominal link is assumed), and the turn it makes on arrival to take on the frame of the robot
    that held the place (so that what that robot measured stays true of its slot)."""

    desired: Mapping[int, float]
    heading: float
    length: float | None = None
    turn: float = 0.0
    reckon_first: bool = False  # dead-reckon the length first, then home (a way odometry knows)


@dataclass(frozen=True)
class HomingEnd:
    """How one mover's homing ended: arrived or not, by landmarks or dead reckoning, and how
    far odometry says it went."""

    arrived: bool
    by_landmarks: bool
    travelled: float
    way: Vector = (0.0, 0.0)  # its displacement by odometry, in its frame as it ended


class _Track:
    """One mover's state while it homes."""

    def __init__(self, goal: HomingGoal, radius: float) -> None:
        self.goal = goal
        self.gain = 1.0
        self.last = math.inf
        self.progress = Progress(radius)
        self.by_landmarks = False
        self.sides: dict[int, float] = {}  # dead reckoning: each crossing landmark's last bearing error
        self.homing: bool | None = None  # how it steered last step: by landmarks, or dead reckoning

    def measure(self, by_landmarks: bool, distance: float) -> None:
        """This step's progress measure; counted afresh when the way of steering changes (a log
        of the bearing error and a distance in metres are not comparable)."""
        if by_landmarks != self.homing:
            self.homing = by_landmarks
            self.progress.restart(distance)
        else:
            self.progress.update(distance)


class Homing(Mover):
    """Moves disc robots by visual homing: the camera, the odometry and the wheels are all it has."""

    def __init__(
        self,
        world: World,
        robot: DiscRobot,
        camera: Camera,
        odometry: Odometry,
        margin: float = 0.97,
        hook: StepHook | None = None,
    ) -> None:
        super().__init__(world, robot, camera.visibility, hook)
        self.camera, self.odometry, self.motors = camera, odometry, Motors(world)
        self.reach = margin * camera.visibility
        self.noise = camera.noise
        self.length_scale = HOMING_GAIN_LENGTH * camera.visibility
        self.last_displacement: dict[int, Vector] = {}  # each robot's last guided drive, by odometry

    def tolerance_for(self, n: int, fix: float = 1.0) -> float:
        """The homing error below which a robot with n landmarks has arrived (see HOMING_TOLERANCE);
        `fix` (`algorithms.homing.spread`) narrows it for landmarks that fix the goal weakly in
        one direction: there the same bearing error is that many times farther off."""
        floor = HOMING_TOLERANCE * fix * self.robot.radius / self.visibility
        return max(floor, 2.0 * self.noise / math.sqrt(max(n, 1)))

    def budget(self, length: float | None) -> int:
        """Physics steps a homing drive of about `length` may take (twice a straight drive's:
        homing slows as it converges)."""
        per_step = self.robot.max_speed(self.world.dt) * self.world.dt
        return 2 * (int(3 * (length or self.visibility) / per_step) + 60)

    def home_all(
        self, goals: Mapping[int, HomingGoal], leaving: Collection[int] = ()
    ) -> dict[int, HomingEnd]:
        """Home several robots at once (a push, 8.1.4); the `leaving` ones start in a base
        station and leave its collision group once odometry says they are clear of it."""
        w = self.world
        tracks = {rid: _Track(g, self.robot.radius) for rid, g in goals.items()}
        releasing = set(leaving)
        for rid in tracks:
            w.set_driven(rid, True)
            self.odometry.start(rid)
        ends: dict[int, HomingEnd] = {}
        budget = max((self.budget(g.length) for g in goals.values()), default=0)
        for _ in range(budget):
            for rid, tr in list(tracks.items()):
                done = self._command(rid, tr)
                if done is not None:
                    ends[rid] = self._end(rid, tr, done)
                    del tracks[rid]
                elif rid in releasing and self._clear_of_base(rid):
                    w.set_passes_bases(rid, False)
                    releasing.discard(rid)
            if not tracks:
                break
            self.step()
            for rid in tracks:
                self.odometry.update(rid)
        for rid, tr in tracks.items():
            ends[rid] = self._end(rid, tr, False)
        for rid in releasing:
            w.set_passes_bases(rid, False)
        w.drain_touches()
        return ends

    def release_by_odometry(self, rid: int, force: bool = False) -> bool:
        """Let rid, leaving a base station, out of its collision group once odometry says it is
        clear of it (or at once, `force`); True when it did."""
        if not (force or self._clear_of_base(rid)):
            return False
        self.world.set_passes_bases(rid, False)
        return True

    def _clear_of_base(self, rid: int) -> bool:
        """The base-release rule on odometry (`rules.released`)."""
        return math.hypot(*self.odometry.displacement(rid)) > RELEASE_DISTANCE * self.robot.radius

    def _end(self, rid: int, tr: _Track, arrived: bool) -> HomingEnd:
        dx, dy = self.odometry.displacement(rid)
        turn = tr.goal.turn if arrived else 0.0
        if turn:
            self.motors.turn(rid, turn)
        c, s = math.cos(turn), math.sin(turn)  # the way, seen from the frame it turned to
        self.world.set_driven(rid, False)
        self.odometry.stop(rid)
        return HomingEnd(arrived, tr.by_landmarks, math.hypot(dx, dy), (c * dx + s * dy, -s * dx + c * dy))

    def back_until(
        self, rid: int, way: Vector, watch: Collection[int], margin: float, undo: bool = False
    ) -> bool:
        """Drive back along `way` (its last displacement, own frame) by odometry until the camera
        sees one of `watch`, then `margin` further (not past where the way began), so that the
        link it found is not on the edge of sight. True when it sees one of them; with `undo`, a
        robot that never does drives forward again to where it began backing off (it left a
        place it knew for one that only the lost robot could have made good)."""
        length = math.hypot(*way)
        if length <= 0.0:
            return bool(self.camera.look(rid, watch).bearings)
        u = (-way[0] / length, -way[1] / length)
        back = self._drive_by(rid, u, length, watch, margin, SEEK_PACE)
        found = bool(self.camera.look(rid, watch).bearings)
        if not found and undo:
            self._undo(rid, back)
        return found

    def seek(
        self,
        rid: int,
        bearing: float,
        length: float,
        watch: Collection[int],
        keep: Collection[int],
        margin: float,
    ) -> bool:
        """Drive slowly along `bearing` (own frame), at most `length`, until the camera sees one of
        `watch`, then `margin` on; if it never does, or has lost one of `keep` there, drive back
        to where it began. True when it found one and kept all of `keep`."""
        moved = self._drive_by(rid, unit(bearing), length, watch, margin, SEEK_PACE)
        found = bool(self.camera.look(rid, watch).bearings)
        ok = found and len(self.camera.look(rid, keep).bearings) == len(keep)
        if not ok:
            self._undo(rid, moved)
        return ok

    def _undo(self, rid: int, moved: Vector) -> None:
        """Drive back by odometry the displacement `moved` (own frame) just made."""
        gone = math.hypot(*moved)
        if gone > 0.0:
            self._drive_by(rid, (-moved[0] / gone, -moved[1] / gone), gone, (), 0.0)

    def _drive_by(
        self, rid: int, u: Vector, length: float, watch: Collection[int], margin: float, pace: float = 1.0
    ) -> Vector:
        """Drive `length` along unit vector u (own frame) by odometry at `pace` times its top
        speed, stopping `margin` after the camera first sees one of `watch` (never, when it is
        empty); the displacement it made."""
        speed = pace * self.robot.max_speed(self.world.dt)
        self.world.set_driven(rid, True)
        self.odometry.start(rid)
        goal, progress = length, Progress(self.robot.radius)
        for _ in range(math.ceil(self.budget(length) / pace)):
            dx, dy = self.odometry.displacement(rid)
            gone = dx * u[0] + dy * u[1]
            if watch and goal == length and self.camera.look(rid, watch).bearings:
                goal = min(length, gone + margin)
            left = goal - gone
            progress.update(left)
            if left <= self.tolerance or progress.stalled(PUSH_STALL_STEPS):
                break
            v = (u[0] * min(speed, left / self.world.dt), u[1] * min(speed, left / self.world.dt))
            cut = self.motors.command(rid, *v)
            if math.hypot(*cut) < BLOCKED * math.hypot(*v):
                self._round_body(rid, v)
            self.step()
            self.odometry.update(rid)
        moved = self.odometry.displacement(rid)
        self.world.set_driven(rid, False)
        self.odometry.stop(rid)
        self.world.drain_touches()
        return moved

    def _command(self, rid: int, tr: _Track) -> bool | None:
        """This step's wheel command for one mover; True / False when its homing is over
        (arrived / gave up), None while it goes on."""
        goal = tr.goal
        seen = self.camera.look(rid, goal.desired.keys()).bearings
        usable = {k: goal.desired[k] for k in seen}
        speed = self.robot.max_speed(self.world.dt)
        if goal.reckon_first and goal.length is not None:
            u = unit(goal.heading)
            dx, dy = self.odometry.displacement(rid)
            if goal.length - (dx * u[0] + dy * u[1]) > self.robot.radius:
                usable = {}  # most of the way by odometry; the last radius by homing
        if determined(usable):  # 7.2.2: two landmarks not collinear with the goal
            tr.by_landmarks = True
            (vx, vy), n = homing_velocity(seen, usable)
            err = math.hypot(vx, vy) / n
            if err < self.tolerance_for(n, spread(usable)):
                return True
            tr.gain = tr.gain * 0.5 if err > tr.last else min(HOMING_MAX_GAIN, tr.gain * 1.25)
            tr.last = err
            step = min(speed * self.world.dt, tr.gain * err * self.length_scale)
            scale = step / (self.world.dt * math.hypot(vx, vy))
            v = (vx * scale, vy * scale)
            # progress is relative: a homing robot slows as it converges (5 % less error is progress)
            tr.measure(True, math.log(err) * self.robot.radius)
        else:  # dead reckoning along the goal's bearing for the remembered length
            u = unit(goal.heading)
            dx, dy = self.odometry.displacement(rid)
            length = goal.length if goal.length is not None else self.reach
            left = length - (dx * u[0] + dy * u[1])
            if tr.by_landmarks:  # it homed off that line and lost its landmarks: to the goal's
                ex, ey = length * u[0] - dx, length * u[1] - dy  # point, not abreast of it
                left = math.hypot(ex, ey)
                if left > 0.0:
                    u = (ex / left, ey / left)
            way = math.atan2(u[1], u[0])
            if left <= self.tolerance or (not goal.reckon_first and _crossed(tr, seen, usable, way)):
                return True
            s = min(speed, left / self.world.dt)
            v = (u[0] * s, u[1] * s)
            tr.measure(False, left)
        if tr.progress.stalled(PUSH_STALL_STEPS):
            return tr.by_landmarks and tr.last < 3.0 * self.tolerance_for(len(usable), spread(usable))
        cut = self.motors.command(rid, *v)
        if math.hypot(*cut) < BLOCKED * math.hypot(*v):
            self._round_body(rid, v)
        return None

    def _round_body(self, rid: int, v: Vector) -> None:
        """Held by a body or a wall it presses on: slide along it, to the side of its command
        (the touch sensor that is pressed gives the direction of the contact, 7.2.3)."""
        press = self.world.pressed(rid)
        if press is None:
            return
        a = press.sensor * 2.0 * math.pi / self.world.touch_sensors  # own frame
        nx, ny = -math.cos(a), -math.sin(a)  # away from the contact
        tx, ty = -ny, nx
        side = 1.0 if tx * v[0] + ty * v[1] >= 0.0 else -1.0
        speed = math.hypot(*v)
        self.motors.command(rid, side * tx * speed + 0.2 * nx * speed, side * ty * speed + 0.2 * ny * speed)


def _crossed(tr: _Track, seen: Mapping[int, float], usable: Mapping[int, float], heading: float) -> bool:
    """Dead reckoning along `heading` with landmarks that do not fix the goal by themselves: one
    whose wanted sight line crosses the way (not within MIN_SPREAD of it) fixes the goal where
    the two lines meet, the one place of the way where its bearing is the wanted one (odometry's
    line and the camera's, 7.2.2's two landmarks not collinear with the goal). True once the
    bearing error of such a landmark changes sign through 0 (not through pi: that is the far
    side of the landmark)."""
    s = math.sin(MIN_SPREAD)
    crossed = False
    for k, want in usable.items():
        if abs(math.sin(want - heading)) <= s:
            continue
        e = wrap_angle(seen[k] - want)
        before = tr.sides.get(k)
        if before is not None and max(abs(e), abs(before)) < 0.5 * math.pi:
            crossed = crossed or e == 0.0 or (e > 0.0) != (before > 0.0)
        tr.sides[k] = e
    return crossed
