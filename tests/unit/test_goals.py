"""Where the ideal motion's test drives aim (control/goals.py), worked out by hand: the apex of
an edge at r_v, the bisector of a wide wedge cut where a link would break, a ray, the step
budget of a drive."""

from __future__ import annotations

import math

import pytest

from swarmphys.algorithms.placement import ApexDrive, BisectorDrive, RayDrive
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.goals import goal_point
from swarmphys.control.mover import Mover
from swarmphys.world.physics import World


def test_a_bisector_drive_stops_where_its_link_to_a_wedge_side_would_break() -> None:
    """Catches a ray-circle cut computed with the wrong sign (the goal at the driver itself):
    i at the origin, j at (3, 0), k at 3 m and 150 degrees; along the 75-degree bisector a
    robot stays within 3.2 m of j up to t = (1.5529 + sqrt(1.5529^2 + 4 x 1.24)) / 2 = 2.134,
    short of 3.2 from i."""
    k = (3.0 * math.cos(math.radians(150)), 3.0 * math.sin(math.radians(150)))
    where = {1: (0.0, 0.0), 2: (3.0, 0.0), 3: k}
    g = goal_point(BisectorDrive(1, 2, 3, 1), where, {}, 3.2, 5.0)
    a = math.radians(75.0)
    assert g == pytest.approx((2.1340 * math.cos(a), 2.1340 * math.sin(a)), abs=2e-4)
    assert math.dist(g, where[2]) == pytest.approx(3.2)


@pytest.mark.parametrize("side", [1, -1])
def test_an_apex_drive_aims_at_the_point_r_from_both_ends(side: int) -> None:
    """Catches the apex on the wrong side or at the wrong height: an edge of 4 m, reach 2.5,
    apex sqrt(2.5^2 - 2^2) = 1.5 off its middle, on the left of i->j for side +1."""
    g = goal_point(ApexDrive(1, 2, side), {1: (0.0, 0.0), 2: (4.0, 0.0)}, {}, 2.5, 5.0)
    assert g == pytest.approx((2.0, 1.5 * side))


def test_a_ray_drive_aims_reach_along_its_bearing_in_the_driver_frame() -> None:
    """Catches a ray bearing read in the world frame instead of the driver's."""
    g = goal_point(RayDrive(1, math.pi / 2), {1: (1.0, 1.0)}, {1: math.pi / 2}, 2.0, 5.0)
    assert g == pytest.approx((-1.0, 1.0))


def test_a_drive_may_take_three_times_the_straight_steps_plus_sixty() -> None:
    """Catches a step budget that divides by the wrong thing: R = 0.1 at 0.8 R a step goes
    0.08 m a step, so 1 m takes 12.5 steps; the budget is int(3 x 12.5) + 60 = 97."""
    w = World([], 0.1)
    m = Mover(w, DiscRobot(0.1), 2.0)
    assert m.step_budget((0.0, 0.0), (0.6, 0.8)) == 97
    assert m.step_budget((0.0, 0.0), (0.0, 0.0)) == 60


def test_a_bisector_drive_turned_a_quarter_turn_stops_at_the_same_point_turned() -> None:
    """Catches a ray-circle cut that mixes up x and y (fx^2 - fy^2 for the squared distance):
    the wedge of the test above turned by 90 degrees (j at (0, 3), k at 3 m and 240 degrees), so
    that j now lies off the x axis; the goal turns with it, 2.134 m along the 165-degree
    bisector, exactly 3.2 m from j."""
    k = (3.0 * math.cos(math.radians(240)), 3.0 * math.sin(math.radians(240)))
    where = {1: (0.0, 0.0), 2: (0.0, 3.0), 3: k}
    g = goal_point(BisectorDrive(1, 2, 3, 1), where, {}, 3.2, 5.0)
    a = math.radians(165.0)
    assert g == pytest.approx((2.1340 * math.cos(a), 2.1340 * math.sin(a)), abs=2e-4)
    assert math.dist(g, where[2]) == pytest.approx(3.2)
