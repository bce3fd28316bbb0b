"""The coverage phase's moves under the homing motion (7.2.2 closed): what robots tell each other
so that a mover can steer by its own camera, and the ground-truth record of how far each homing
placement ended from where the ideal controller would have put it.

Messages carry bearings only: a robot's view (ids and bearings in its own frame) and, with the
mutual bearings of sender and receiver, how the sender's frame is turned from the receiver's
(`algorithms.homing.frame_rotation`). Slots keep, as their robots' memory, the length odometry
measured the last time a robot came along a link (for places the landmarks do not fix).
The truth (`slot_pos`, `world.position`) is read here only for the placement-error record and
the state's bookkeeping, never to steer.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from swarmphys.algorithms.homing import frame_rotation, in_frame
from swarmphys.algorithms.items import Expansion
from swarmphys.control.guided import FRAME, brief_for, guided_drive
from swarmphys.control.homing import Homing, HomingGoal
from swarmphys.control.result import DriveResult
from swarmphys.phases.episode import Episode

__all__ = ["HomingMoves", "StartView"]

Point = tuple[float, float]


@dataclass(frozen=True)
class StartView:
    """What a driver and the robot that will take its slot saw of each other and of the others
    when the driver set off (the push reads them once the driver has gone)."""

    driver: int
    view: dict[int, float]  # the driver's view, by robot id
    follower: int | None  # the robot behind it on the path (or the base robot)
    to_driver: float  # the follower's bearing of the driver
    rotation: float  # the driver's frame against the follower's (h_driver - h_follower)


class HomingMoves:
    """Test drives, pushes and returns of one episode, steered by homing."""

    def __init__(self, episode: Episode, homing: Homing) -> None:
        self.episode, self.homing = episode, homing
        self.lengths: dict[frozenset[int], float] = {}  # link -> the length odometry last measured
        self.errors: list[float] = []  # ground truth: each placement's distance from the ideal's
        self.dead_reckoned = 0  # push movers whose landmarks did not fix their goal
        self.starts: dict[int, StartView] = {}  # driver -> what it and its follower saw when it set off
        self.set_off: dict[int, dict[int, float]] = {}  # driver -> its view where it set off

    # -- messages -------------------------------------------------------------------------
    def _view(self, rid: int) -> dict[int, float]:
        return dict(self.episode.camera.perceive(rid).bearings)

    def _rotation(self, me: int, mine: Mapping[int, float], other: int, theirs: Mapping[int, float]) -> float:
        """The other's frame against mine from our mutual bearings (0 when we cannot see each
        other: a newcomer leaving a base station is launched in the base robot's frame)."""
        if other in mine and me in theirs:
            return frame_rotation(mine[other], theirs[me])
        return 0.0

    def launch(self, newcomer: int, base_robot: int) -> None:
        """A robot leaves a base station in the base robot's frame (the base launches it so)."""
        w = self.episode.world
        w.set_angle(newcomer, w.angle(base_robot))

    # -- the test drive -------------------------------------------------------------------
    def test_drive(self, exp: Expansion, driver: int, keep_all: bool, from_base: bool) -> DriveResult:
        """Steer the test drive by the planner's bearings and the driver's camera (`guided`)."""
        ep = self.episode
        role = exp.path[-1]
        robot_of = {s: ep.robot_at[s] for s in (*exp.keep, *_slots(exp)) if s in ep.robot_at}
        robot_of[role] = ep.robot_at[role] if from_base else driver
        own = self._view(driver)
        self.set_off[driver] = own
        follower = ep.robot_at[exp.path[-2]] if len(exp.path) > 1 else None
        if follower is not None:
            seen = self._view(follower)
            self.starts[driver] = StartView(
                driver, own, follower, seen.get(driver, 0.0), self._rotation(follower, seen, driver, own)
            )

        def message(other: int) -> dict[int, float]:
            theirs = self._view(other)
            rot = self._rotation(driver, own, other, theirs)
            return {**in_frame(theirs, rot), FRAME: rot}

        brief = brief_for(exp.drive, role, driver, robot_of, own, message, exp.keep, self.homing.reach)
        return guided_drive(self.homing, driver, brief, own, keep_all, leaving=from_base)

    def go_back(self, driver: int, moved: Collection[int] = ()) -> bool:
        """A rejected driver returns to where it set off: back along its way by odometry, then
        homing on the bearings it saw there (`moved`: robots that have moved since). True if it
        got there."""
        start = self.set_off.pop(driver, {})
        dx, dy = self.homing.last_displacement.pop(driver, (0.0, 0.0))
        still = {k: b for k, b in start.items() if k not in moved and k in self.episode.slot_of}
        goal = HomingGoal(still, math.atan2(-dy, -dx), math.hypot(dx, dy))
        return self.homing.home_all({driver: goal})[driver].arrived

    # -- the push -------------------------------------------------------------------------
    def push(
        self,
        movers: list[int],
        dest: list[int],
        froms: list[int],
        drivers: Collection[int],
        leaving: Collection[int],
    ) -> dict[int, bool]:
        """Every mover homes on the bearings its predecessor measured in the slot it takes:
        `froms[k]` is the slot movers[k] leaves, `dest[k]` the one it takes; `drivers` are the
        robots that test-drove this step (their views are those of when they set off)."""
        ep = self.episode
        moving = set(movers) | set(drivers)
        ahead = {d: ep.robot_at[d] for d in dest}
        truth = {r: ep.slot_pos[d] for r, d in zip(movers, dest, strict=True)}  # for the record only
        goals: dict[int, HomingGoal] = {}
        for r, d, f in zip(movers, dest, froms, strict=True):
            q = ahead[d]
            goals[r] = self._goal(r, q, moving | {r, q}, self.lengths.get(frozenset((f, d))))
        ends = self.homing.home_all(goals, leaving)
        for r, d, f in zip(movers, dest, froms, strict=True):
            self.dead_reckoned += not ends[r].by_landmarks
            if ends[r].arrived:
                self.lengths[frozenset((f, d))] = ends[r].travelled
            self.errors.append(math.dist(ep.world.position(r), truth[r]))
        self.starts.clear()
        return {r: e.arrived for r, e in ends.items()}

    def _goal(self, r: int, q: int, exclude: set[int], length: float | None) -> HomingGoal:
        """Mover r's goal: predecessor q's view (now, or when it set off as a driver), turned
        into r's frame; landmarks are robots that stand still and hold a slot."""
        ep = self.episode
        mine = self._view(r)
        start = self.starts.get(q)
        if start is not None:  # q test-drove this step: r is the robot behind it (or a newcomer
            theirs = start.view  # launched in the base robot's frame, which was behind it)
            rot, heading = start.rotation, start.to_driver
        else:
            theirs = self._view(q)
            rot = self._rotation(r, mine, q, theirs)
            heading = mine.get(q, 0.0)
        landmarks = {
            k: b for k, b in theirs.items() if k not in exclude and k in ep.slot_of and k not in ep.dead
        }
        return HomingGoal(in_frame(landmarks, rot), heading, length, rot)

    def record(self, where: Point, ideal: Point) -> None:
        """Ground truth: a homing placement ended at `where`; the ideal controller's was `ideal`."""
        self.errors.append(math.dist(where, ideal))

    def figures(self) -> dict[str, float | int]:
        """The state's homing figures: placement error against the ideal (mean, max, count)
        and the push movers that went by dead reckoning."""
        errs = self.errors
        return {
            "placement_error_mean": round(sum(errs) / len(errs), 6) if errs else 0.0,
            "placement_error_max": round(max(errs), 6) if errs else 0.0,
            "placements_measured": len(errs),
            "dead_reckoned": self.dead_reckoned,
        }


def _slots(exp: Expansion) -> tuple[int, ...]:
    """The slots the expansion's drive names."""
    d = exp.drive
    return tuple(
        x for x in (getattr(d, "i", None), getattr(d, "j", None), getattr(d, "k", None)) if x is not None
    )
