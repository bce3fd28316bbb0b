"""The kinematic drive (control/car_kinematic.py): eq. 7.3 under a law with no walls; when it
counts a target as reached, and the signed speed it feeds back to the law (odometry)."""

from __future__ import annotations

import itertools
import math

import pytest

from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.control.car_kinematic import drive_to
from swarmphys.control.car_law import LawParams

R = 0.25
MODEL = FrontWheeledCar.for_robot(R)  # L = 1.5 R = 0.375, v_FOR = 4 R/s = 1, v_BACK = 0.5
PARAMS = LawParams(MODEL.wheelbase, MODEL.max_speed, MODEL.max_reverse)  # b = 0.5


def test_a_car_exactly_at_the_tolerance_has_arrived_without_moving() -> None:
    """Catches a tightened reach test: a car whose distance to the target equals the tolerance
    is there at time 0, having driven nothing."""
    d = drive_to(MODEL, "heuristic", PARAMS, CarState(0.0, 0.0, 0.0), (1.0, 0.0), tolerance=1.0)
    assert d.reached and d.time == 0.0 and d.length == 0.0
    assert len(d.path) == 1  # the start only


def test_below_the_wheelbase_the_car_coasts_halving_its_speed_every_step() -> None:
    """Catches the fed-back speed in the wrong unit (metres a step for metres a second): within L
    of its target the heuristic law sets v = (1 - b) times the speed the car just had, b = 1/2,
    so driving straight at a target ahead each step is half as long as the one before."""
    target = (2.0, 0.0)
    d = drive_to(MODEL, "heuristic", PARAMS, CarState(0.0, 0.0, 0.0), target, tolerance=0.0, time_limit=3.0)
    assert not d.reached  # it stops short of the target, inside L
    xy = d.path[:, :2]
    steps = [math.dist(a, b) for a, b in itertools.pairwise(xy)]
    inside = [k for k in range(len(steps)) if math.dist(xy[k], target) < MODEL.wheelbase]
    first = inside[0]
    assert steps[first - 1] > 0.01  # it came in at speed (more than 0.3 m/s)
    for k in inside[:6]:
        assert steps[k] == pytest.approx(0.5 * steps[k - 1], rel=1e-9)
    assert math.dist(xy[-1], target) < MODEL.wheelbase


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_turning_through_north_the_car_still_knows_it_drives_forward(side: float) -> None:
    """Catches a signed speed whose sign is taken from a distorted heading (dx / cos theta): a
    car facing +y (cos theta = 0) that turns toward a target ahead and to one side drives forward
    all the way; it must never take itself for reversing."""
    d = drive_to(
        MODEL, "heuristic", PARAMS, CarState(0.0, 0.0, math.pi / 2), (-side * 1.5, 3.0), time_limit=20.0
    )
    assert d.reached and not d.reversed
