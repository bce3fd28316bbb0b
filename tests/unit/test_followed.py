"""Walls a slot's robot has already followed (`algorithms.followed`): a second chance along one
closes unrun, and a robot's second chance follows on for the goals of its other waiting ones."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from swarmphys.algorithms.coverage import CoveragePlanner, Outcome
from swarmphys.algorithms.followed import STRAIGHT_TURN, FollowedWalls, covers
from swarmphys.algorithms.items import GapItem, Trace
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

R, RV = 0.1, 2.5
FAR, TOL = 0.3 * RV, 2.0 * R


def _wall(a: float, b: float, y: float = 0.0) -> tuple[tuple[float, float], ...]:
    """Wall points every R from x = a to x = b along y, as a wall follower records them."""
    n = max(1, round((b - a) / R))
    return tuple((a + (b - a) * k / n, y) for k in range(n + 1))


def _reach(x0: float, goal: tuple[float, float], side: int) -> float:
    """Where along y = 0, from x0 on `side`, a follower toward `goal` stalled at x0 gives up."""
    d0 = math.dist((x0, 0.0), goal)
    gx, gy = goal
    # |(x, 0) - goal| = d0 + FAR - TOL
    return gx + side * math.sqrt((d0 + FAR - TOL) ** 2 - gy**2)


xs = st.floats(-3.0, 3.0)
depths = st.floats(0.3, 3.0)


@given(x0=xs, gx=xs, h=depths, left=st.floats(0.0, 12.0), right=st.floats(0.0, 12.0))
def test_a_straight_wall_covers_a_stall_when_it_reaches_the_give_up_points_both_ways(
    x0: float, gx: float, h: float, left: float, right: float
) -> None:
    stall = Trace(1, (x0, 0.0), (gx, h))
    track = _wall(x0 - left, x0 + right)
    lo, hi = _reach(x0, (gx, h), -1), _reach(x0, (gx, h), 1)
    margin = 1.5 * R  # the points lie R apart
    if x0 - left < lo - margin and x0 + right > hi + margin:
        assert covers([track], stall, FAR, TOL)
    if x0 - left > lo + margin or x0 + right < hi - margin:
        assert not covers([track], stall, FAR, TOL)


@given(x0=xs, gx=xs, h=depths, extra=st.floats(-10.0, 10.0), y=st.floats(-1.0, 1.0))
def test_more_followed_wall_never_uncovers_a_stall(
    x0: float, gx: float, h: float, extra: float, y: float
) -> None:
    stall = Trace(1, (x0, 0.0), (gx, h))
    base = [_wall(x0 - 2.0, x0 + 1.0)]
    more = [*base, _wall(min(x0, extra), max(x0, extra), y)]
    assert covers(more, stall, FAR, TOL) >= covers(base, stall, FAR, TOL)


def test_a_wall_that_does_not_pass_the_stall_or_is_cut_covers_nothing() -> None:
    stall = Trace(1, (0.0, 0.0), (0.0, 1.0))
    assert covers([_wall(-10.0, 10.0)], stall, FAR, TOL)
    assert not covers([_wall(-10.0, 10.0, y=0.5)], stall, FAR, TOL)  # another wall, 5 R off
    # the same wall with a stretch of 4 R never followed beside the stall
    cut = [_wall(-10.0, -0.2), _wall(0.2, 10.0)]
    assert covers(cut, stall, FAR, TOL)  # 0.4 m: within TOL of each piece, joined through it
    gap = [_wall(-10.0, -0.6), _wall(-0.1, 10.0)]
    assert not covers(gap, stall, FAR, TOL)  # 0.5 m unfollowed: the left reach is not joined


def test_only_the_same_robots_straight_walls_are_remembered() -> None:
    mem = FollowedWalls(FAR, TOL)
    a, b, c = GapItem(5, 1, 2), GapItem(5, 1, 3), GapItem(5, 1, 0)
    stall = Trace(7, (0.0, 0.0), (0.0, 1.0))
    assert not mem.stalled(a, 5, stall) and not mem.stalled(b, 6, stall)  # b: another slot
    wall = _wall(-10.0, 10.0)
    waiting = {a, b}.__contains__
    assert mem.followed(5, Trace(8, stall.stop, stall.aim, wall), waiting) == []  # another robot
    assert mem.followed(5, Trace(7, stall.stop, stall.aim, wall, turned=STRAIGHT_TURN), waiting) == []
    assert mem.skipped == 0
    # a room's inner corner turns the wall toward it: remembered, and it closes a (not b)
    assert mem.followed(5, Trace(7, stall.stop, stall.aim, wall, turned=-math.pi / 2), waiting) == [a]
    assert mem.skipped == 1
    # an item of slot 5 stalled there from now on closes at once
    assert mem.stalled(c, 5, Trace(7, (1.0, 0.0), (1.5, 1.0)))
    assert not mem.stalled(c, 5, Trace(8, (1.0, 0.0), (1.5, 1.0)))  # not another robot's
    assert mem.skipped == 2


def test_the_planner_closes_a_second_chance_its_robot_already_followed_unrun() -> None:
    p = CoveragePlanner("swarmphys", directions=4, seed=3, followed=(FAR, TOL))
    p.new_slot(base=True)
    p.observe({1: {}})
    first = [p.next_expansion() for _ in range(4)]
    # two probes a wall stopped beside each other, two that found nothing
    p.reject(first[0].item, Outcome("wall", True, trace=Trace(9, (0.0, 0.5), (0.3, 2.0))))
    p.reject(first[1].item, Outcome("wall", True, trace=Trace(9, (0.2, 0.5), (-0.3, 2.0))))
    for e in first[2:]:
        p.reject(e.item, Outcome("stuck", True))
    chance = p.next_expansion()
    assert chance is not None and chance.follow == 1
    # the first second chance carries the other's stall and goal: it follows on for it too
    other = first[1].item if chance.item == first[0].item else first[0].item
    assert [t.stop for t in chance.also] == [(0.2, 0.5) if other == first[1].item else (0.0, 0.5)]
    wall = _wall(-5.0, 5.0, y=0.5)
    p.reject(chance.item, Outcome("stuck", True, stalled=True, trace=Trace(9, (0.0, 0.5), (0.3, 2.0), wall)))
    # the other one's wall was all followed: it closed unrun, and nothing is open
    assert other in p.closed and p.open_items() == 0 and p.next_expansion() is None
    assert p.followed is not None and p.followed.skipped == 1


def test_a_wall_follower_follows_on_for_another_goal_and_gives_up_where_that_one_would() -> None:
    wall = ((-20.0, 1.0), (20.0, 1.0))
    goal, other = (0.3, 2.4), (3.0, 2.4)
    held = math.dist((0.3, 1.0 - R), goal)
    held_other = math.dist((0.3, 1.0 - R), other)
    ends = []
    for also in ((), ((other, held_other),)):
        w = World([wall], R)
        w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0))
        res = Controller(w, DiscRobot(R), RV).wall_drive(1, goal, [], hand=1, also=also)
        assert res.status == "stuck" and res.stalled and not res.rounded
        # the remembered track: where it pressed on the wall, from its stall to where it turned
        assert res.wall_track and all(abs(y - (1.0 - R)) < 0.05 * R for _, y in res.wall_track)
        xs = [p[0] for p in res.wall_track]
        ends.append((min(xs), max(xs)))
    (lo0, hi0), (lo1, hi1) = ends
    # alone it turns where it is GIVE_UP r_v farther from its own goal, both ways
    assert hi0 == pytest.approx(goal[0] + math.sqrt((held + FAR) ** 2 - (1.4 + R) ** 2), abs=2 * R)
    # with the other goal it goes on until it is that far from both: farther toward the other
    assert hi1 == pytest.approx(other[0] + math.sqrt((held_other + FAR) ** 2 - (1.4 + R) ** 2), abs=2 * R)
    assert hi1 > hi0 + 1.0 and lo1 == pytest.approx(lo0, abs=2 * R)
