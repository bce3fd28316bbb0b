"""Several robots driven at once (control/group.py) in the fast regime, where a step is longer
than a body: movers must not pass through each other, nor stop for one they would miss."""

from __future__ import annotations

import math

import pytest

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

R = 0.1
FAST = DiscRobot(R, min_travel=1.0)  # 1 m a step: ten radii, far beyond 0.8 R


def _two(a: tuple[float, float], b: tuple[float, float]) -> tuple[World, Controller]:
    w = World([((-9.0, -9.0), (9.0, -9.0))], R)
    w.add_robot(1, *FAST.build(a, 0.0))
    w.add_robot(2, *FAST.build(b, 0.0))
    return w, Controller(w, FAST, 5.0)


def test_fast_movers_driven_at_each_other_stop_touching() -> None:
    """Catches a contact distance other than 2R (scaled wrongly, or squared wrongly): two fast
    movers 3 m apart swap places head-on. Step 1 takes each 1 m (1 m apart after it); in step 2
    they close at 2 m a step and touch (0.2 m apart) at 0.4 of it: they stop at x = 1.4 and
    1.6, neither passing the other nor stopping short, and neither arrives."""
    assert FAST.fast
    w, ctl = _two((0.0, 0.0), (3.0, 0.0))
    assert ctl.move_all({1: (3.0, 0.0), 2: (0.0, 0.0)}) == {1: False, 2: False}
    assert w.position(1) == pytest.approx((1.4, 0.0), abs=1e-9)
    assert w.position(2) == pytest.approx((1.6, 0.0), abs=1e-9)
    assert math.dist(w.position(1), w.position(2)) == pytest.approx(2 * R)


def test_fast_movers_on_lanes_five_radii_apart_pass_each_other() -> None:
    """Catches movers cut short for a meeting that never comes: on parallel lanes 0.5 m apart
    (5 R, more than the 2R of contact) the two swap ends of their lanes unhindered."""
    w, ctl = _two((0.0, 0.0), (3.0, 0.5))
    assert ctl.move_all({1: (3.0, 0.0), 2: (0.0, 0.5)}) == {1: True, 2: True}
    assert w.position(1) == pytest.approx((3.0, 0.0), abs=0.02 * R)
    assert w.position(2) == pytest.approx((0.0, 0.5), abs=0.02 * R)
