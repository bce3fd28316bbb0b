"""The disc robot's velocity command (bodies/disc.py): toward the target without overshoot,
capped at 0.8 R per step, with values worked out by hand."""

from __future__ import annotations

import pytest

from swarmphys.bodies.disc import DiscRobot


def test_a_target_exactly_one_unit_away_is_driven_toward_at_full_speed() -> None:
    """Catches the at-the-target test done against the wrong distance: only a robot standing on
    its target stops. R = 1, dt = 1: the cap is 0.8 R / dt = 0.8, below the distance 1.0, so the
    command is 0.8 along the way (here +x, then the diagonal 3-4-5)."""
    robot = DiscRobot(1.0)
    assert robot.velocity_toward((0.0, 0.0), (1.0, 0.0), 1.0) == pytest.approx((0.8, 0.0))
    assert robot.velocity_toward((2.0, 2.0), (2.6, 2.8), 1.0) == pytest.approx((0.48, 0.64))  # 1.0 away
    assert robot.velocity_toward((2.0, 2.0), (2.0, 2.0), 1.0) == (0.0, 0.0)  # on the target
    # nearer than one step: the whole way in one step, no overshoot (0.5 away, dt = 1)
    assert robot.velocity_toward((0.0, 0.0), (0.0, 0.5), 1.0) == pytest.approx((0.0, 0.5))
