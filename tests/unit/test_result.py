"""What a drive reports (control/result.py): a drive that met no wall says so."""

from __future__ import annotations

import math

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.control.result import DriveStatus
from swarmphys.world.physics import World

R, RV = 0.1, 2.5


def test_a_drive_across_open_floor_reports_no_wall_no_stall_and_no_rounding() -> None:
    """Catches a report that claims a wall by default: a straight test drive 1 m across an
    empty room arrives, and no wall deflected it (walled), held it (stalled) or was gone round
    (rounded); it touched nothing and keeps no path (only the wall follower records one)."""
    w = World([((-5.0, -5.0), (5.0, -5.0)), ((5.0, -5.0), (5.0, 5.0))], R)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), 0.0))
    res = Controller(w, DiscRobot(R), RV).test_drive(1, (0.6, 0.8), [])
    assert res.status == DriveStatus.ARRIVED
    assert math.isclose(res.travelled, 1.0, abs_tol=0.02 * R)
    assert (res.walled, res.stalled, res.rounded) == (False, False, False)
    assert res.wall_sensors == () and res.touched == () and res.path == ()
