"""The motion layer: realises the planner's bearing-defined drives as physical moves.

It stands in for the bearing-based visual-homing controller of 7.2.2 (which the thesis
assumes always converges): given a goal the robots define by bearings, it computes where
that goal is in the world and drives the body there through the physics step. Walls and
bodies stop it; touch sensors report; it returns what the robot itself can tell.

`Controller` is the one object the coverage phase drives robots with; each kind of drive lives
in a module of its own (goals, straight, wall_follow, group, routes) and the thresholds of all
of them in `rules`.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

from swarmphys.algorithms.placement import Drive
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.goals import goal_point
from swarmphys.control.group import move_all
from swarmphys.control.mover import Mover, StepHook
from swarmphys.control.result import DriveResult, DriveStatus
from swarmphys.control.routes import drive_route
from swarmphys.control.rules import CONVEX_TURN, FOLLOW_BUDGET_FACTOR, GIVE_UP, GRAZE
from swarmphys.control.straight import drive_straight
from swarmphys.control.wall_follow import WallFollower, run_together
from swarmphys.world.physics import World

__all__ = ["CONVEX_TURN", "GIVE_UP", "Controller", "DriveResult", "DriveStatus", "WallDrive"]

Point = tuple[float, float]


@dataclass(frozen=True)
class WallDrive:
    """One wall-following drive of a batch (`Controller.wall_drives`): who, where to, the links
    it came from, the base station it leaves (if any) and the hand it follows walls with."""

    rid: int
    target: Point
    keep: list[Point]
    release: Point | None
    hand: int
    also: tuple[tuple[Point, float], ...] = ()  # other goals it follows on for (`WallFollower`)


class Controller(Mover):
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
        super().__init__(world, robot, visibility, hook)
        self.reach = margin * visibility
        self.give_up = GIVE_UP * visibility

    def goal(self, drive: Drive, where: Mapping[int, Point], heading: Mapping[int, float]) -> Point:
        """World point of a bearing-defined drive; `where`/`heading` give each slot's true pose."""
        return goal_point(drive, where, heading, self.reach, self.visibility)

    def test_drive(
        self,
        rid: int,
        target: Point,
        keep: list[Point],
        release: Point | None = None,
        max_steps: int | None = None,
        keep_all: bool = False,
    ) -> DriveResult:
        """The test drive of 8.1.4, straight at target (see `straight.drive_straight`)."""
        return drive_straight(self, rid, target, keep, release, max_steps, keep_all)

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
        also: Sequence[tuple[Point, float]] = (),
    ) -> DriveResult:
        """Drive one robot toward target, sliding along the walls it touches; stop at a robot
        contact, on arrival, when its last link to the `keep` points is about to break, or when
        it stops progressing. With hand +1 / -1 it follows a wall that stalls it (the bug
        algorithm of `wall_follow.WallFollower`) and gives up `give_up` (default GIVE_UP r_v)
        farther from its goal than where it stalled, and from each of the `also` goals than their
        own stall distances."""
        follower, limit = self._follower(rid, target, keep, release, hand, max_steps, give_up, inert, also)
        return follower.run(limit)

    def wall_drives(self, drives: Sequence[WallDrive], inert: Collection[int] = ()) -> list[DriveResult]:
        """Several wall-following drives (as `wall_drive`, hand != 0) in the same physics steps:
        the second chances of one deployment step, chosen apart. Each driver holds no link for
        another (it is on its way, not where the network stands)."""
        drivers = {d.rid for d in drives}
        made = [
            self._follower(d.rid, d.target, d.keep, d.release, d.hand, None, None, {*inert, *drivers}, d.also)
            for d in drives
        ]
        return run_together(self, [f for f, _ in made], [n for _, n in made])

    def _follower(
        self,
        rid: int,
        target: Point,
        keep: list[Point],
        release: Point | None,
        hand: int,
        max_steps: int | None,
        give_up: float | None,
        inert: Collection[int],
        also: Sequence[tuple[Point, float]] = (),
    ) -> tuple[WallFollower, int]:
        """A wall follower for one drive, and its step budget."""
        start = self.world.position(rid)
        limit = max_steps or self.step_budget(start, target) * (FOLLOW_BUDGET_FACTOR if hand else 1)
        far = self.give_up if give_up is None else give_up
        follower = WallFollower(
            self, rid, target, keep, release=release, hand=hand, far=far, inert=inert, also=also
        )
        return follower, limit

    def retrace(self, rid: int, path: tuple[Point, ...]) -> bool:
        """Drive back along a recorded path (odometry) to its first point, cutting straight to
        the earliest way point no wall stands between; True if it got there."""
        return self.retrace_all({rid: path})[rid]

    def retrace_all(self, paths: Mapping[int, tuple[Point, ...]]) -> dict[int, bool]:
        """`retrace` for several robots at once (each drives its next way point in the same
        physics steps as the others); which got back to their path's first point."""
        w = self.world
        at = {rid: len(path) - 1 for rid, path in paths.items()}
        failed: set[int] = set()
        while going := [r for r, k in at.items() if k > 0 and r not in failed]:
            targets = {}
            for rid in going:
                here, k = w.position(rid), at[rid]
                at[rid] = next((j for j in range(k) if w.clear_path(rid, here, paths[rid][j], GRAZE)), k - 1)
                targets[rid] = paths[rid][at[rid]]
            for rid, ok in self.move_all(targets).items():
                if not ok and math.dist(w.position(rid), targets[rid]) > self.robot.radius:
                    failed.add(rid)  # blocked on the way: it did not get back
        return {rid: rid not in failed for rid in paths}

    def drive_round(self, rid: int, target: Point) -> bool:
        """Drive rid to target, following the walls that hold it there (both ways round); back
        where it started if it does not get there. True if it got there."""
        res = self.wall_drive(rid, target, [], hand=1, give_up=self.visibility)
        if res.status == DriveStatus.ARRIVED:
            return True
        self.retrace(rid, res.path)
        return False

    def move_all(
        self,
        targets: Mapping[int, Point],
        release: Mapping[int, Point] | None = None,
        avoid: bool = False,
    ) -> dict[int, bool]:
        """Drive several robots at once to their targets (see `group.move_all`)."""
        return move_all(self, targets, release, avoid)

    def drive_route(self, rid: int, route: list[Point], near: float) -> bool:
        """Drive one robot home through `route` (see `routes.drive_route`)."""
        return drive_route(self, rid, route, near)
