"""The shared motion rules (progress, stalling, base release) against values worked out by hand
from the rules as they are specified (a drive progresses when it gets nearer by more than 0.05 R;
a robot has left its base station beyond 2.2 R). No constant is imported from the module."""

from __future__ import annotations

import math

import pytest

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.control.rules import Progress, progressed, released
from swarmphys.world.physics import World


@pytest.mark.parametrize(
    ("dist", "best", "radius", "expected"),
    [
        (1.0, 1.06, 1.0, True),  # 0.06 R nearer: progress
        (1.0, 1.04, 1.0, False),  # 0.04 R: not enough
        (1.0, 1.05, 1.0, False),  # exactly 0.05 R: the rule asks for more
        (2.0, 2.011, 0.2, True),  # 0.011 m with R = 0.2 m (0.01 m needed)
        (2.0, 2.009, 0.2, False),
        (3.0, math.inf, 0.1, True),  # the first reading always counts
        (1.2, 1.0, 1.0, False),  # farther away
    ],
)
def test_progress_needs_a_twentieth_of_a_radius(dist, best, radius, expected):
    """Catches a progress rule that accepts any gain, the wrong sign of the gain, a gain not
    scaled by R, or a tie counted as progress."""
    assert progressed(dist, best, radius) is expected


def test_progress_counts_steps_since_it_last_got_nearer_and_restarts():
    """Catches a counter that resets on every step, counts down, or a stall one step early or
    late: 3 steps without gain are "more than 2" but not "more than 3"."""
    p = Progress(1.0)
    assert p.best == math.inf and p.since == 0 and not p.stalled(0)
    p.update(5.0)  # first reading: progress
    assert (p.best, p.since) == (5.0, 0)
    for _ in range(3):
        p.update(4.97)  # 0.03 R nearer each time is not progress against best 5.0
    assert (p.best, p.since) == (5.0, 3)
    assert p.stalled(2) and not p.stalled(3)
    p.update(4.9)  # 0.1 R nearer than best: counts
    assert (p.best, p.since) == (4.9, 0) and not p.stalled(0)
    p.update(6.0)
    p.restart(6.0)  # a wall follower heading for its goal again counts from here
    assert (p.best, p.since) == (6.0, 0)
    p.update(5.9)
    assert p.best == 5.9


@pytest.mark.parametrize(
    ("d", "expected"),
    [(2.21, True), (2.19, False), (0.0, False), (5.0, True)],
)
def test_a_robot_leaves_its_base_station_beyond_2_2_radii(d, expected):
    """Catches a release distance not in radii, or the comparison turned (released while still
    inside the base's reach)."""
    base = (1.0, -2.0)
    radius = 0.25
    p = (base[0] + d * radius * 0.6, base[1] - d * radius * 0.8)  # d R away, off the axes
    assert released(p, base, radius) is expected


@pytest.mark.parametrize("hand", [1, -1])
def test_a_wall_follower_follows_the_wall_it_touches_not_one_six_tenths_of_r_beyond(hand: int) -> None:
    """Catches walls counted from too far off for the normal a wall follower follows (the rule:
    within 0.5 R of contact): in a corridor 2.6 R wide a robot pushed against its top wall A
    has the bottom wall B 1.6 R from its centre, 0.6 R beyond contact. Only A is followed, so it
    slides out of the corridor's end and round A to its goal above; were B counted, the two
    opposite normals would cancel and leave it no wall to follow."""
    r = 0.1
    top = ((-1.0, 1.0), (1.0, 1.0))
    bottom = ((-1.0, 1.0 - 2.6 * r), (1.0, 1.0 - 2.6 * r))
    w = World([top, bottom], r)
    w.add_robot(1, *DiscRobot(r).build((0.0, 1.0 - 1.3 * r), 0.0))  # mid-corridor
    res = Controller(w, DiscRobot(r), 2.5).wall_drive(1, (0.0, 2.0), [], hand=hand)
    assert res.status == "arrived" and res.stalled and res.rounded
    assert math.dist(w.position(1), (0.0, 2.0)) <= 0.02 * r
