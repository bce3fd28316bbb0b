"""The guided test drives (control/guided.py) when the robot at the other end is not in view at
the start: the driver assumes it stands a nominal link (the reach) along the bearing it was
given, and drives to the goal that place defines. Goals worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.guided import Brief, guided_drive
from swarmphys.control.homing import Homing
from swarmphys.control.result import DriveStatus
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera, Odometry

R, R_V = 0.25, 5.0
LEG = 0.97 * R_V  # the reach: where a link is about to break (margin 0.97)
ROOM = [((-10.0, -10.0), (10.0, -10.0)), ((10.0, -10.0), (10.0, 10.0)),
        ((10.0, 10.0), (-10.0, 10.0)), ((-10.0, 10.0), (-10.0, -10.0))]  # fmt: skip
UNSEEN = 7  # the other end's robot: no body in the world, so never in view


def _drive(brief: Brief) -> tuple[World, DriveStatus]:
    """Drive robot 1 from the origin, heading +x (its frame is the world's), with an empty start view."""
    w = World(ROOM, R)
    disc = DiscRobot(R)
    w.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    h = Homing(w, disc, Camera(w, R_V, 0.0, np.random.default_rng(0)), Odometry(w))
    res = guided_drive(h, 1, brief, {}, keep_all=False, leaving=False)
    return w, res.status


def test_an_apex_drive_with_its_other_end_unseen_goes_sixty_degrees_off_the_edge() -> None:
    """Catches the assumed place of the unseen other end built from the wrong components of its
    bearing: along bearing 0 it stands at (LEG, 0), so the apex at LEG from both ends is the
    equilateral one, 60 degrees to the left (side +1): LEG (cos 60, sin 60)."""
    w, status = _drive(Brief("apex", 0.0, UNSEEN, side=1, stop_at=LEG, watch=(UNSEEN,)))
    assert status == DriveStatus.ARRIVED
    a = math.radians(60.0)
    assert w.position(1) == pytest.approx((LEG * math.cos(a), LEG * math.sin(a)), abs=0.05 * R)


def test_a_rays_drive_with_its_other_end_unseen_goes_the_nominal_link_along_its_ray() -> None:
    """Catches the same for two rays meeting: the other end assumed LEG along the driver's own
    ray (bearing 0.5 rad) starts its ray on the driver's, so they meet nowhere ahead of both and
    the goal is that place, LEG along the ray: LEG (cos 0.5, sin 0.5)."""
    w, status = _drive(Brief("rays", 0.5, UNSEEN, other_ray=2.0, watch=(UNSEEN,)))
    assert status == DriveStatus.ARRIVED
    assert w.position(1) == pytest.approx((LEG * math.cos(0.5), LEG * math.sin(0.5)), abs=0.05 * R)
