"""The wall-following drive of a second chance: a bug algorithm (after Bug2, Lumelsky and
Stepanov 1987) run on touch sensors and odometry, no map (7.2.3, 8.1.4).

The robot heads for its goal (`Mode.HEADING`), sliding along the walls it touches. A wall that
holds it short of its goal (it stalls) ends the drive when hand is 0; otherwise the robot follows
that wall (`Mode.FOLLOWING`): once the wall has turned away by CONVEX_TURN (it rounded a corner
of the obstacle) and the robot is closer to its goal than where it stalled, it heads for the goal
again. When the wall leads it GIVE_UP r_v farther from its goal than where it stalled, or it is
wedged, it follows the wall the other way round, back past where it stalled, and gives up there
too.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Collection, Sequence
from enum import Enum

from swarmphys.algorithms.followed import STRAIGHT_TURN
from swarmphys.control.mover import Mover
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.control.rules import (
    BLOCKED,
    CONVEX_TURN,
    STALL_STEPS,
    STILL,
    TOUCH_ARRIVAL,
    WALL_PRESS,
    WALL_REACH,
    WEDGED_STEPS,
    Progress,
)
from swarmphys.world.physics import TouchEvent

__all__ = ["Mode", "WallFollower", "linked", "run_together"]

Point = tuple[float, float]
Vector = tuple[float, float]


class Mode(Enum):
    """What the wall follower does this step."""

    HEADING = "heading"  # straight for its goal, sliding along what it touches
    FOLLOWING = "following"  # along the wall that stalled it, hand +1 / -1 round the obstacle


def linked(
    m: Mover, rid: int, p: Point, anchor: Point | None, keep: list[Point], inert: Collection[int] = ()
) -> Point | None:
    """A keep slot or another robot (not an `inert` one) that would still see robot rid at p (the
    one it saw last if it still does); None when no link would hold."""

    def holds(q: Point) -> bool:
        return math.dist(p, q) < m.visibility and m.world.line_of_sight(p, q)

    if anchor is not None and holds(anchor):
        return anchor
    for q in keep:
        if holds(q):
            return q
    w = m.world
    for o in sorted(w.robots_within(p, m.visibility)):
        if o != rid and o not in inert and holds(w.position(o)):
            return w.position(o)
    return None


class WallFollower:
    """One wall-following drive of robot rid to target. hand +1 starts following in the
    direction the wall deflected it (counter-clockwise round the obstacle when it hit head-on),
    -1 the other way, 0 never follows. The `keep` links only say where it came from: it goes on
    while any robot (or keep slot) still sees it; `inert` robots (dead bodies, 8.1.4) answer
    nobody and hold no link. It backs off a neck narrower than itself. The path is recorded so
    that a rejected drive can be retraced."""

    def __init__(
        self,
        m: Mover,
        rid: int,
        target: Point,
        keep: list[Point],
        *,
        release: Point | None,
        hand: int,
        far: float,
        inert: Collection[int],
        also: Sequence[tuple[Point, float]] = (),
    ) -> None:
        self.m, self.rid, self.target, self.keep = m, rid, target, keep
        self.release, self.hand, self.far, self.inert = release, hand, far, inert
        # other goals and the distances at which walls stalled drives toward them: it goes on
        # while any of them is within its stall distance plus `far` (`algorithms.followed`)
        self.also = tuple(also)
        self.speed = m.robot.max_speed(m.world.dt)
        self.status = DriveStatus.STUCK
        self.mode = Mode.HEADING
        self.walled = self.stalled = self.rounded = False
        self.bumped: tuple[int, ...] = ()  # the robots it touched
        self.progress = Progress(m.robot.radius)  # while heading for its goal
        self.wedged = 0  # steps without motion while following
        self.stall_d = math.inf  # its distance to the goal where it stalled
        self.turned = 0.0  # how far the wall it follows has turned away (rad)
        # the most the wall turned away from it after turning toward it least (a convex corner
        # after a room's inner one still counts), over the whole drive; and that least
        self.turned_most, self._least = 0.0, 0.0
        # where it pressed on the wall it followed: a point every R while following and at each
        # turn round (the walls followed memory's track, `algorithms.followed`)
        self.wall_track: list[Point] = []
        self.turns, self.armed = 1, True  # once the other way round, from where it gave up
        self.normal: Vector | None = None  # the normal of the wall it follows
        self.first: Point | None = None  # where it first touched a wall
        self.anchor: Point | None = None  # a robot (or keep slot) it is linked to
        self.start = m.world.position(rid)
        self.path = [self.start]
        # where it stood before this step, its distance to the goal and whether it pressed still
        self._was: tuple[Point, float, bool] = (self.start, math.inf, False)

    def run(self, limit: int) -> DriveResult:
        """Drive for at most `limit` physics steps."""
        self.begin()
        for _ in range(limit):
            if self._step():
                break
        return self.end()

    def begin(self) -> None:
        """The drive starts: the body is driven, and only touches from now on count."""
        w = self.m.world
        w.set_driven(self.rid, True)
        w.drain_touches()

    def end(self) -> DriveResult:
        """The drive ends: the body is parked where it stands, and this is what it did."""
        w = self.m.world
        w.set_driven(self.rid, False)
        here = w.position(self.rid)
        self.path.append(here)
        walls = tuple(sorted({t.sensor for t in w.touching_walls(self.rid)}))
        if self.mode is Mode.FOLLOWING and walls:
            self._on_wall(True)
        return DriveResult(
            self.status,
            math.dist(self.start, here),
            walls,
            self.bumped,
            self.walled,
            self.stalled,
            self.rounded,
            tuple(self.path),
            self.turned_most,
            tuple(self.wall_track),
        )

    # -- one physics step --------------------------------------------------------------------
    def _step(self) -> bool:
        """One step of the drive; True when the drive ends."""
        if self.command():
            return True
        self.m.step()
        return self.after([t for t in self.m.world.drain_touches() if t.robot == self.rid])

    def command(self) -> bool:
        """Before a physics step: this step's velocity; True when the drive ends here (arrived,
        its last link about to break, or pushing against a robot)."""
        w, R = self.m.world, self.m.robot.radius
        p = w.position(self.rid)
        if self.walled and math.dist(p, self.path[-1]) > R:
            self.path.append(p)  # a way point to retrace
        dist = math.dist(p, self.target)
        if dist <= self.m.tolerance:
            self.status = DriveStatus.ARRIVED
            return True
        v = self._velocity(p, dist)
        w.set_velocity(self.rid, *v)
        cut = w.velocity(self.rid)  # what the walls and bodies it touches let it do this step
        nxt = (p[0] + cut[0] * w.dt, p[1] + cut[1] * w.dt)
        self.anchor = linked(self.m, self.rid, nxt, self.anchor, self.keep, self.inert)
        if self.keep and self.anchor is None:
            self.status = DriveStatus.SIGHT  # its last link is about to break
            return True
        press = w.pressed(self.rid)
        blocked = math.hypot(*cut) < BLOCKED * math.hypot(*v)
        if press is not None and press.kind == "robot" and blocked:
            self.status, self.bumped = DriveStatus.ROBOT, (press.other,)  # pushing against a robot
            return True
        if press is not None:
            self._touch(p)
        if self.release is not None and self.m.release(self.rid, p, self.release):
            self.release = None
        self._was = (p, dist, blocked and press is not None)
        return False

    def after(self, hits: list[TouchEvent]) -> bool:
        """After the physics step, with its touch events of this robot: True when the drive ends
        (what it touched, a neck, or the mode's rule)."""
        p, dist, pressed_still = self._was
        if self._touched(p, hits):
            return True
        if self.mode is Mode.FOLLOWING:
            return self._follow_on(p, dist)
        return self._head_on(dist, pressed_still)

    def _velocity(self, p: Point, dist: float) -> Vector:
        """This step's command: toward the goal, or along the wall it follows; it leaves the
        wall once it has rounded the obstacle nearer its goal than where it stalled (Bug2)."""
        v = self.m.robot.velocity_toward(p, self.target, self.m.world.dt)
        R = self.m.robot.radius
        if self.mode is Mode.FOLLOWING and dist < self.stall_d - R and self.turned >= CONVEX_TURN:
            self.mode, self.rounded = Mode.HEADING, True
            self.progress.restart(dist)
        if self.mode is Mode.FOLLOWING:
            return self._along_wall()
        return v

    def _along_wall(self) -> Vector:
        """Along the wall it follows at full speed, pressing into it; the turn of the wall's
        normal since the last step adds to `turned`."""
        normal = self.normal
        touching = self.m.world.wall_normal(self.rid, margin=WALL_REACH)
        if touching is not None:
            self._on_wall(False)
        n = touching or normal
        assert n is not None and normal is not None
        self.turned += self.hand * math.atan2(
            normal[0] * n[1] - normal[1] * n[0], normal[0] * n[0] + normal[1] * n[1]
        )
        self.normal = normal = n
        self._least = min(self._least, self.turned)
        self.turned_most = max(self.turned_most, self.turned - self._least)
        t = (-normal[1] * self.hand, normal[0] * self.hand)  # along the wall
        speed = self.speed
        v = (speed * (t[0] - WALL_PRESS * normal[0]), speed * (t[1] - WALL_PRESS * normal[1]))
        scale = speed / math.hypot(*v)
        return (v[0] * scale, v[1] * scale)

    def _touch(self, p: Point) -> None:
        """It touches a wall (or a body) at p: from now on it records its way."""
        self.walled, self.first = True, self.first or p

    def _touched(self, p: Point, hits: list[TouchEvent]) -> bool:
        """The step's touches; True when they end the drive: a robot, or a neck narrower than
        itself (it backs off to p, where it stood a step ago)."""
        w = self.m.world
        if any(h.kind == "robot" for h in hits):
            near = math.dist(w.position(self.rid), self.target) <= TOUCH_ARRIVAL * self.m.robot.radius
            self.status = DriveStatus.ARRIVED if near else DriveStatus.ROBOT
            self.bumped = tuple(h.other for h in hits if h.kind == "robot")
            return True
        if hits:
            self._touch(w.position(self.rid))
        if self.walled and w.squeezed(self.rid):
            w.move_back(self.rid, p)  # a neck narrower than the robot: back off, do not squeeze in
            return True
        return False

    # -- after the step: the two modes --------------------------------------------------------
    def _follow_on(self, p: Point, dist: float) -> bool:
        """Following: wedged, or led GIVE_UP r_v away from the goal, it turns round once (back
        past where it stalled, where it is armed again); the second time it gives up."""
        R = self.m.robot.radius
        moved = math.dist(self.m.world.position(self.rid), p)
        self.wedged = self.wedged + 1 if moved < STILL * R else 0
        self.armed = self.armed or dist < self.stall_d + R  # (back) near where it stalled
        if self.wedged > WEDGED_STEPS or (self.armed and dist > self.stall_d + self.far and self._led_off(p)):
            if self.turns == 0:
                return True  # wedged, or the wall leads away from the goal, both ways round
            self._turn_round()
        return False

    def _led_off(self, p: Point) -> bool:
        """Has the wall led it `far` farther than their stall distances from the `also` goals?
        Once the wall has turned away by STRAIGHT_TURN they no longer count: the wall will not
        be remembered for them (`algorithms.followed`), so only its own goal keeps it going."""
        if self.turned_most >= STRAIGHT_TURN:
            return True
        return all(math.dist(p, g) > d + self.far for g, d in self.also)

    def _on_wall(self, always: bool) -> None:
        """Record where it presses on the wall it follows (R after the last such point, or
        `always`: where it turns round or ends)."""
        p = self.m.world.position(self.rid)
        if always or not self.wall_track or math.dist(p, self.wall_track[-1]) >= self.m.robot.radius:
            self.wall_track.append(p)

    def _turn_round(self) -> None:
        """Follow the wall the other way round (once), disarmed until back near where it stalled."""
        self._on_wall(True)
        self.turns -= 1
        self.hand = -self.hand
        self.wedged, self.turned, self.armed, self._least = 0, 0.0, False, 0.0

    def _head_on(self, dist: float, pressed_still: bool) -> bool:
        """Heading for the goal: a drive that stops progressing, or is pushed still against
        what it touches, has stalled; then it ends, or (hand != 0, at a wall) follows the wall."""
        self.progress.update(dist)
        if not (self.progress.stalled(STALL_STEPS) or pressed_still):
            return False
        self.stalled = self.walled
        if self.hand == 0 or not self.walled:
            return True
        return not self._start_following(dist)

    def _start_following(self, dist: float) -> bool:
        """Start following the wall that stalled it at `dist` from the goal; False when it
        touches no wall to follow. The hand turns if it slid clockwise round the obstacle."""
        w = self.m.world
        self.mode, self.stall_d, self.wedged, self.turned = Mode.FOLLOWING, dist, 0, 0.0
        self._least = 0.0
        n = w.wall_normal(self.rid, margin=WALL_REACH)
        if n is None:
            return False
        self.normal = n
        here = w.position(self.rid)
        first = self.first
        slid = (here[0] - first[0], here[1] - first[1]) if first else (0.0, 0.0)
        if -n[1] * slid[0] + n[0] * slid[1] < 0.0:  # it slid clockwise round the obstacle
            self.hand = -self.hand
        return True


def run_together(m: Mover, followers: Sequence[WallFollower], limits: Sequence[int]) -> list[DriveResult]:
    """Several wall-following drives in the same physics steps (second chances of one deployment
    step, chosen apart), each for at most its `limit` steps; each sees only its own touches, and
    the others' robots hold no link for it (they are not where the network stands)."""
    for f in followers:
        f.begin()
    results: dict[int, DriveResult] = {}
    live = list(range(len(followers)))
    for step in itertools.count():
        going = []
        for k in live:
            if step >= limits[k] or followers[k].command():
                results[k] = followers[k].end()
            else:
                going.append(k)
        if not going:
            break
        m.step()
        hits: dict[int, list[TouchEvent]] = {}
        for t in m.world.drain_touches():
            hits.setdefault(t.robot, []).append(t)
        live = []
        for k in going:
            if followers[k].after(hits.get(followers[k].rid, [])):
                results[k] = followers[k].end()
            else:
                live.append(k)
    return [results[k] for k in range(len(followers))]
