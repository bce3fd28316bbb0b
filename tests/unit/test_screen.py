"""The screen of second chances (`algorithms/screen.py`, off by default) against cases worked out
by hand in the driver's own frame: the touch ring's wall normal, the goal's bearing, the robots
it sees. No constant is imported from the module (25 and 75 degrees are its documented values)."""

from __future__ import annotations

import math

import pytest

from swarmphys.algorithms.items import Outcome
from swarmphys.algorithms.screen import watched

D = math.radians


def _stop(goal_deg: float, touch_deg=(-10.0, 10.0), seen_deg=(), home_deg=None) -> Outcome:
    """A first drive stopped by a wall: touch sensors at touch_deg, robots seen at seen_deg."""
    return Outcome(
        "wall",
        False,
        wall_touches=tuple(D(t) for t in touch_deg),
        view=tuple((k, D(b)) for k, b in enumerate(seen_deg)),
        goal=D(goal_deg),
        home=None if home_deg is None else D(home_deg),
    )


@pytest.mark.parametrize(
    ("goal", "seen", "home", "expected"),
    [
        (0.0, (90.0, -90.0), None, True),  # head on, robots along the wall both ways
        (0.0, (160.0, -160.0), None, True),  # 70 degrees off each direction: still within 75
        (0.0, (170.0, -90.0), None, False),  # 80 degrees off one of them: not watched that way
        (0.0, (90.0,), 180.0, False),  # home is straight behind: 90 off both directions
        (0.0, (90.0,), -120.0, True),  # home 30 degrees off the other direction
        (0.0, (90.0,), None, False),  # nobody the other way (a file's end in a corridor)
        (30.0, (90.0, -90.0), None, False),  # met at a slant (30 > 25 degrees): keeps its chance
        (20.0, (90.0, -90.0), None, True),
    ],
)
def test_a_wall_met_head_on_and_watched_both_ways_needs_no_second_chance(goal, seen, home, expected):
    """Catches a screen that looks the same way twice, or toward the wall instead of along it,
    a head-on angle or a watching angle that moved, or the place it started from ignored."""
    assert watched(_stop(goal, seen_deg=seen, home_deg=home)) is expected


def test_without_a_wall_touch_or_a_goal_nothing_is_screened() -> None:
    """Catches a screen that closes an item no wall stopped."""
    assert not watched(_stop(0.0, touch_deg=(), seen_deg=(90.0, -90.0)))
    o = _stop(0.0, seen_deg=(90.0, -90.0))
    assert not watched(Outcome(o.status, o.room, o.wall_touches, view=o.view, goal=None))
