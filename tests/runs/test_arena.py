"""Dispatch among pillars: the pillared arena of tests/floors/maps.py imported from its occupancy
grid, one fire between pillars, every car checked against the geometry of the pillars."""

from __future__ import annotations

import dataclasses
import math

import pytest
from shapely.geometry import Point, Polygon

from swarmphys import import_map, run_coverage
from swarmphys.scenario.spec import EventSpec
from tests.floors.maps import ARENA_EVENTS, ARENA_PILLARS, pillared_arena

PILLAR_RADIUS = 0.15  # the grid's discs are 0.3 m across
R = 0.105


@pytest.fixture(scope="module")
def arena(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    return import_map(pillared_arena(tmp_path_factory.mktemp("arena")), radius=R, visibility=1.0).scenario


def test_every_fire_of_the_arena_lies_on_the_floor_between_pillars(arena) -> None:  # type: ignore[no-untyped-def]
    """Catches a fire placed inside a pillar (one of the ten once sat on a pillar's centre, and
    no robot could see it): each is at least a pillar's radius from every pillar centre, and
    the scenario accepts it."""
    for at in ARENA_EVENTS:
        assert min(math.dist(at, c) for c in ARENA_PILLARS) > PILLAR_RADIUS + R
        arena.with_overrides(events=[EventSpec(at, lam=2.0, threshold=0.1)])  # raises when off the floor


@pytest.mark.parametrize("at", [(2.1, 2.9), (2.1, 1.7)])
def test_a_car_stuck_behind_an_arrived_car_in_a_gap_trades_targets_and_all_arrive(arena, at) -> None:  # type: ignore[no-untyped-def]
    """Catches cars that wait for ever behind a car that arrived first in the gap between two
    pillars (the way to the stuck car's target): they trade targets (corners are
    interchangeable), and every car ends within a wheelbase of a distinct target, outside every
    pillar, without a wall touch. At (2.1, 1.7) the trade is a chain of arrived cars, and the
    spots taken are tighter than a car's clearance (neighbours arrived close), so the way into
    each keeps the room the car that stood there had."""
    scn = arena.with_overrides(events=[EventSpec(at, lam=2.0, threshold=0.1)])
    (e,) = run_coverage(scn).dispatch["events"]
    assert e["status"] == "dispatched"
    assert e["traded"], f"the fire at {at} has a car behind an arrived one"
    for chain in e["traded"]:  # the stuck car, then the arrived cars whose targets moved along
        assert len(chain) >= 2 and all(str(r) in e["reached"] for r in chain)
    _all_arrive(e, scn.obstacles)


def _all_arrive(e: dict, obstacles) -> None:  # type: ignore[no-untyped-def,type-arg]
    """Every car ends within a wheelbase of a distinct target, outside every pillar, with no
    wall touch."""
    targets = {r: tuple(t) for r, t in e["targets"].items()}
    assert len(set(targets.values())) == len(targets)
    pillars = [Polygon(o) for o in obstacles]
    for r, t in targets.items():
        final = e["final"][r][:2]
        assert math.dist(final, t) <= 0.16  # the wheelbase of a car of R = 0.105 (Table 7.1)
        assert all(p.distance(Point(final)) >= R - 0.01 for p in pillars)
    assert all(e["reached"].values())
    assert sum(e["wall_touches"].values()) == 0


def test_a_car_boxed_in_by_a_pillar_and_an_arrived_car_gets_room_and_all_arrive(arena) -> None:  # type: ignore[no-untyped-def]
    """Catches a car that gives up boxed in: at (2.9, 2.1) a car starts with a pillar just ahead
    and a car behind that arrives at once (its target is where it stands), so no stroke of a
    K-turn is left to it. The arrived car drives straight out of the way and back, and every car
    arrives, that one included, with no robot touched."""
    scn = arena.with_overrides(events=[EventSpec((2.9, 2.1), lam=2.0, threshold=0.1)])
    (e,) = run_coverage(scn).dispatch["events"]
    assert e["status"] == "dispatched"
    assert e["made_room"], "no car made room"
    for maker, boxed in e["made_room"]:
        assert maker != boxed and e["reached"][str(maker)] and e["reached"][str(boxed)]
    assert sum(e["robot_touches"].values()) == 0
    _all_arrive(e, scn.obstacles)


def test_a_car_that_cannot_reverse_is_never_asked_to_make_room(arena) -> None:  # type: ignore[no-untyped-def]
    """Catches a car sent out on a stroke it cannot drive back (max_reverse 0: out or back is
    backward), which would leave it off its spot for good."""
    scn = arena.with_overrides(events=[EventSpec((2.9, 2.1), lam=2.0, threshold=0.1)])
    scn = dataclasses.replace(scn, dispatch=dataclasses.replace(scn.dispatch, max_reverse=0.0))
    (e,) = run_coverage(scn).dispatch["events"]
    assert e["status"] == "dispatched" and e["made_room"] == []
