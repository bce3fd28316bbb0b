"""Where an event's cars go (phases/dispatch_plan.py): the reason the state file gives for each
polygon corner that had to move, recomputed from the floor's geometry and the robots' places;
and how far out a car with no route to its corner looks for a target it can reach."""

from __future__ import annotations

import math
import os
from collections.abc import Callable

import pytest

from swarmphys import run_coverage
from swarmphys.phases.dispatch_plan import Plan, RoutePlanner
from swarmphys.scenario.spec import EventSpec, RobotSpec, Scenario, validate
from swarmphys.world.physics import World

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

SIDE = 6.0  # a 6 x 6 room
R = 0.2
RV = 2.0
WALL_ROOM = 2.0 * R  # a car keeps 2 R from every wall (formats.md, 10.2) ...
ROBOT_ROOM = 2.0 * R + R  # ... and its body of radius R keeps 2 R from a standing robot's body
FIRE = (5.3, 3.2)  # 0.7 m from the east wall: corners fall outside, and one is unreachable

Point = tuple[float, float]
Reach = Callable[[int, list[Point]], Callable[[Point], bool]]

# A car with no route to its corner looks on the polygon's circle (radius RHO) and on circles
# R, 2 R, 3 R, 4 R farther out for a point it can reach (the comment on `_WIDER`).
RHO = 1.0
CORNER = (RHO, 0.0)  # the event at the origin, the car's corner due east
FARTHEST = RHO + 4.0 * R  # 1.8: the outermost circle searched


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


def _room() -> Scenario:
    """A 10 x 10 room round the origin (its walls only matter: they are far from the search)."""
    return Scenario(
        "room", ((-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)), ((0.0, 0.0),), RobotSpec(R, RV)
    )


def _reachable_beyond(d: float) -> Reach:
    """A car that can reach every point farther than d from the event, and no nearer one."""
    return lambda _car, _others: lambda p: math.hypot(*p) > d


def _retarget(reach: Reach) -> Plan:
    """The plan of car 7, assigned CORNER but with no route to it, once retargeted."""
    scn = _room()
    planner = RoutePlanner(World(scn.walls(), R), scn)
    plan = Plan({7: CORNER}, {}, {7: [CORNER]}, {7})
    return planner._retarget(plan, [], (0.0, 0.0), RHO, reach, lambda _car, p: [p])


def test_a_car_without_a_route_looks_up_to_4_r_beyond_the_polygon() -> None:
    """Catches a search for a reachable target that goes on past the documented circles (up to
    4 R beyond the polygon's): a car that can reach nothing nearer than 4.5 R beyond stays, and
    says why; one that can reach 3.5 R beyond goes to the circle 4 R beyond, by its corner."""
    near = _retarget(_reachable_beyond(RHO + 3.5 * R))
    assert near.targets[7] == pytest.approx((FARTHEST, 0.0))
    assert near.moved[7] == (CORNER, "unreachable for its car") and not near.stays
    far = _retarget(_reachable_beyond(RHO + 4.5 * R))
    assert 7 not in far.targets and 7 not in far.routes
    assert "no route keeping 0.4 m from every wall" in far.stays[7]


# A car parked by coverage in an alcove of the west wall whose mouth (0.5 m) is narrower than a
# car's clearance band (2 x 2 R = 0.8 m) and wider than its body (0.4 m): it has no way out.
ALCOVE = (
    ((0.0, 3.35), (1.3, 3.35), (1.3, 3.5), (0.0, 3.5)),  # north lip
    ((0.0, 2.5), (1.3, 2.5), (1.3, 2.65), (0.0, 2.65)),  # south lip
    ((1.3, 3.25), (1.45, 3.25), (1.45, 3.5), (1.3, 3.5)),  # north tab of the mouth
    ((1.3, 2.5), (1.45, 2.5), (1.45, 2.75), (1.3, 2.75)),  # south tab of the mouth
)


def test_a_car_walled_in_an_alcove_stays_and_says_why_instead_of_driving_at_the_wall() -> None:
    """Catches the retargeting of cars with no route skipped (`if not plan.direct` turned
    round): car 2 stands in an alcove it cannot leave keeping 2 R from the walls, so the plan
    keeps it where it is with the reason, and no car of the plan drives straight at its corner;
    car 3, in the open, gets a route to its corner."""
    from swarmphys.algorithms.detection import EventReading
    from swarmphys.algorithms.localisation import Localisation, Pose
    from swarmphys.bodies.disc import DiscRobot

    scn = validate(
        Scenario(
            "alcove",
            ((0.0, 0.0), (SIDE, 0.0), (SIDE, SIDE), (0.0, SIDE)),
            ((5.0, 5.0),),
            RobotSpec(R, RV),
            obstacles=ALCOVE,
        )
    )
    world = World(scn.walls(), R)
    at = {1: (3.0, 3.0), 2: (0.8, 3.0), 3: (4.0, 3.0)}  # the leader, the walled-in car, a free car
    for rid, p in at.items():
        world.add_robot(rid, *DiscRobot(R).build(p, 0.0))
    leader = Pose(*at[1], 0.0)  # leader frame: the world moved by (-3, -3)
    loc = Localisation(1, (-1.0, 0.0), {r: Pose(x - 3.0, y - 3.0, 0.0) for r, (x, y) in at.items()}, {})
    readings = {r: EventReading(r, 1.0, None, {}) for r in at}
    plan = RoutePlanner(world, scn).plan(loc, readings, [1, 2, 3], [2, 3], leader, 1.0, False)
    assert plan.direct == set()
    assert 2 not in plan.targets and "no route keeping 0.4 m" in plan.stays[2]
    assert 3 in plan.targets and plan.routes[3][-1] == plan.targets[3]
