"""The thresholds of the disc robots' motion rules, each in one place and named for what it means.

Lengths are multiples of the robot radius R unless said otherwise; step counts are physics steps.
The drives (straight test drive, wall follower, pushes, routes home) and the dispatch's cars share
the progress rule (`progressed`, `Progress`) and the base-release rule (`released`).
"""

from __future__ import annotations

import math

__all__ = [
    "ARRIVAL_TOLERANCE",
    "BLOCKED",
    "BUDGET_EXTRA_STEPS",
    "BUDGET_FACTOR",
    "CONVEX_TURN",
    "FOLLOW_BUDGET_FACTOR",
    "GIVE_UP",
    "GRAZE",
    "PROGRESS_GAIN",
    "PUSH_STALL_STEPS",
    "RELEASE_DISTANCE",
    "ROUND_BODY_BLOCKED",
    "ROUTE_STALL_STEPS",
    "STALL_STEPS",
    "STILL",
    "TOUCH_ARRIVAL",
    "WALL_PRESS",
    "WALL_REACH",
    "WAYPOINT_PASSED",
    "WEDGED_STEPS",
    "Progress",
    "progressed",
    "released",
]

Point = tuple[float, float]

# -- arriving and getting nearer ----------------------------------------------------------------
ARRIVAL_TOLERANCE = 0.02  # (R) a robot this close to its goal has arrived
TOUCH_ARRIVAL = 0.25  # (R) a touch this close to its goal ends the drive as an arrival
PROGRESS_GAIN = 0.05  # (R) a drive gets nearer its goal only when it beats its best distance by this
STALL_STEPS = 15  # a drive to a goal that got no nearer for more steps than this has stalled
PUSH_STALL_STEPS = 30  # ... the same for a robot of a push (several robots moving at once)
ROUTE_STALL_STEPS = 60  # ... and for a robot driving a route home to one of its waypoints
WAYPOINT_PASSED = 2.5  # (R) a route's waypoint (not its last) counts as passed at least this close

# -- touching: what the world let it do against what it asked -------------------------------------
BLOCKED = 0.05  # a robot whose velocity the world cut below this share of its command is blocked
ROUND_BODY_BLOCKED = 0.5  # one held below this share by a resting body goes round that body

# -- leaving a base station --------------------------------------------------------------------
RELEASE_DISTANCE = 2.2  # (R) a robot this far from its base station leaves its collision group

# -- following a wall (the bug algorithm of a second chance) -------------------------------------
# A wall follower has gone round an obstacle (a pillar's corner, the mouth of a side corridor or
# a door) once the wall it follows has turned away from it by this much (rad).
CONVEX_TURN = math.pi / 3
# ... and one that has got this much (times r_v) farther from its goal than where it stalled
# gives up: the wall leads away.
GIVE_UP = 0.3
WALL_REACH = 0.5  # (R) the walls within this of contact are the ones it follows (their normal)
WALL_PRESS = 0.5  # share of its speed it presses into the wall while it slides along it
STILL = 0.02  # (R) a wall follower's step shorter than this is no motion at all
WEDGED_STEPS = 15  # a wall follower that made no motion for more steps than this is wedged
# (R) a way back may cut straight to an earlier point of the way when a disc this much thinner
# than the sweep clears the line: a wall follower ends at the sweep's distance from the wall it
# slid along (to a rounding error), and a swept query from a point in contact meets that wall at
# once, whichever way it leads; the way back then stopped at every way point (R apart).
GRAZE = 0.03

# -- step budgets -----------------------------------------------------------------------------
BUDGET_FACTOR = 3  # a drive gets this many times the steps a straight full-speed drive needs
BUDGET_EXTRA_STEPS = 60  # ... plus this many
FOLLOW_BUDGET_FACTOR = 6  # ... and a wall follower this many times that


def progressed(dist: float, best: float, radius: float) -> bool:
    """The progress rule: is `dist` (to the goal) nearer than `best` by PROGRESS_GAIN R?"""
    return dist < best - PROGRESS_GAIN * radius


def released(p: Point, base: Point, radius: float) -> bool:
    """The base-release rule: is a robot at p clear of its base station at `base`?"""
    return math.dist(p, base) > RELEASE_DISTANCE * radius


class Progress:
    """A drive's progress toward one goal: its best distance so far and the steps since it last
    got nearer by the progress rule."""

    def __init__(self, radius: float) -> None:
        self.radius = radius
        self.best = math.inf
        self.since = 0

    def update(self, dist: float) -> None:
        """Record this step's distance to the goal."""
        if progressed(dist, self.best, self.radius):
            self.best, self.since = dist, 0
        else:
            self.since += 1

    def restart(self, dist: float) -> None:
        """Count again from `dist` (a wall follower that heads for its goal again)."""
        self.best, self.since = dist, 0

    def stalled(self, steps: int) -> bool:
        """Has it got no nearer for more than `steps` steps?"""
        return self.since > steps
