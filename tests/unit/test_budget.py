"""A run's budget follows its floor, as the README's option table and docs/formats.md give it:
10 x the area bound robots (at least 100), 20 cycles a robot plus 100, 4 x max-robots cycles
without progress, 600 s + 0.5 s per robot of the bound; values worked out by hand."""

from __future__ import annotations

import math

import pytest

from swarmphys.phases.budget import budget_for
from swarmphys.phases.coverage import angle_tolerance
from swarmphys.scenario.spec import CoverageParams


@pytest.mark.parametrize(
    ("bound", "robots", "cycles", "stall", "wall"),
    [
        (23.0, 230, 4700, 920, 611.5),  # the default room (docs/formats.md's example)
        (4.0, 100, 2100, 400, 602.0),  # a small floor: at least 100 robots
        (1000.0, 10000, 200100, 40000, 1100.0),
    ],
)
def test_the_default_budget_follows_the_area_bound(bound, robots, cycles, stall, wall) -> None:
    """Catches a budget rule whose factor, floor or sign moved (a wall-time cap that shrinks
    with the floor, a robot cap of 100 on a hall)."""
    b = budget_for(CoverageParams(), bound)
    assert (b.max_robots, b.max_cycles, b.stall_cycles) == (robots, cycles, stall)
    assert b.max_wall_s == pytest.approx(wall)


def test_set_limits_win_and_each_ends_the_run_with_its_reason() -> None:
    """Catches a limit checked one step late or early, or a reason naming the wrong limit."""
    b = budget_for(CoverageParams(max_robots=50, max_cycles=70, stall_cycles=9, max_wall_s=3.0), 23.0)
    assert (b.max_robots, b.max_cycles, b.stall_cycles, b.max_wall_s) == (50, 70, 9, 3.0)
    assert budget_for(CoverageParams(max_cycles=70), 23.0, max_cycles=5).max_cycles == 5
    assert b.exceeded(49, 70, 8, 3.0) is None
    assert "max_robots (50)" in (b.exceeded(50, 1, 0, 0.0) or "")
    assert "cycle limit (70)" in (b.exceeded(1, 71, 0, 0.0) or "")
    assert "no progress in 9 cycles" in (b.exceeded(1, 1, 9, 0.0) or "")
    assert "wall-time limit (3 s)" in (b.exceeded(1, 1, 0, 3.01) or "")


def test_the_angle_tolerance_is_three_sigma_of_a_difference_of_two_bearings() -> None:
    """Catches a tolerance that divides by the noise or drops the sqrt(2) of a difference of two
    independent noisy bearings (docs/rules.md: 3 sqrt(2) sigma)."""
    assert angle_tolerance(math.radians(1.0)) == pytest.approx(math.radians(3.0 * math.sqrt(2.0)))
    assert angle_tolerance(math.radians(10.0)) == pytest.approx(math.radians(42.426), abs=1e-4)
    assert angle_tolerance(0.0) == 1e-9
