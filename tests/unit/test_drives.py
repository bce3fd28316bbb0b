"""The motion layer's own drives (control/drives.py): driving back along a recorded path."""

from __future__ import annotations

import math

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

R, RV = 0.1, 2.5
BOX = [
    ((-3.0, -3.0), (3.0, -3.0)),
    ((3.0, -3.0), (3.0, 3.0)),
    ((3.0, 3.0), (-3.0, 3.0)),
    ((-3.0, 3.0), (-3.0, -3.0)),
]


def _controller(start: tuple[float, float]) -> tuple[World, Controller]:
    w = World(BOX, R)
    w.add_robot(1, *DiscRobot(R).build(start, 0.0))
    return w, Controller(w, DiscRobot(R), RV)


def test_retracing_a_one_leg_path_drives_back_to_its_start() -> None:
    """Catches a retrace that skips the path's last leg: a robot at the end of a path of two
    points (its start and where it stopped, 1.5 m on) drives back to the start, not staying put."""
    path = ((-1.0, 0.5), (0.5, 0.5))
    w, ctl = _controller(path[-1])
    assert ctl.retrace(1, path)
    assert math.dist(w.position(1), path[0]) <= 0.05 * R  # within the arrival tolerance (0.02 R)
