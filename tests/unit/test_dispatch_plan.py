"""Where an event's cars go (phases/dispatch_plan.py): the reason the state file gives for each
polygon corner that had to move, recomputed from the floor's geometry and the robots' places."""

from __future__ import annotations

import math
import os

from swarmphys import run_coverage
from swarmphys.scenario.spec import EventSpec, RobotSpec, Scenario, validate

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

SIDE = 6.0  # a 6 x 6 room
R = 0.2
RV = 2.0
WALL_ROOM = 2.0 * R  # a car keeps 2 R from every wall (formats.md, 10.2) ...
ROBOT_ROOM = 2.0 * R + R  # ... and its body of radius R keeps 2 R from a standing robot's body
FIRE = (5.3, 3.2)  # 0.7 m from the east wall: corners fall outside, and one is unreachable

Point = tuple[float, float]


def _expected_reason(p: Point, standing: list[Point]) -> str:
    """Why a corner at p cannot be a target, worked out from the room's four walls."""
    x, y = p
    if not (0.0 < x < SIDE and 0.0 < y < SIDE):
        return "in an obstacle or outside the floor"
    if min(x, y, SIDE - x, SIDE - y) < WALL_ROOM:
        return "too close to a wall"
    if any(math.dist(p, q) < ROBOT_ROOM for q in standing):
        return "too close to a standing robot"
    return "unreachable or too close to another target"


def test_each_moved_corner_says_why_it_moved() -> None:
    """Catches a reason test turned round: a corner inside the floor called "outside the floor",
    or one clear of every standing robot called "too close to a standing robot"."""
    scn = Scenario(
        "room",
        ((0.0, 0.0), (SIDE, 0.0), (SIDE, SIDE), (0.0, SIDE)),
        ((1.0, 1.0),),
        RobotSpec(R, RV),
        events=(EventSpec(FIRE, lam=1.0),),
    )
    r = run_coverage(validate(scn))
    (e,) = r.dispatch["events"]
    cars = {int(c) for c in e["targets"]}
    standing = [(b.x, b.y) for b in r.robots if b.id not in cars]  # where they stood when it was planned
    reasons = {c: m["reason"] for c, m in e["targets_moved"].items()}
    expected = {c: _expected_reason(tuple(m["from"]), standing) for c, m in e["targets_moved"].items()}
    assert reasons == expected
    # the case is one that tells them apart: corners outside the floor and one inside, in the clear
    assert {"in an obstacle or outside the floor", "unreachable or too close to another target"} <= set(
        expected.values()
    )
