"""What a drive of a disc robot reports: how it ended (`DriveStatus`) and what the robot can tell
of it (odometry, touch sensors, the path it went)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

__all__ = ["DriveResult", "DriveStatus"]

Point = tuple[float, float]


class DriveStatus(StrEnum):
    """How a drive ended. A StrEnum: each member equals its string, so the planner, which
    compares plain strings, reads it unchanged."""

    ARRIVED = "arrived"  # within tolerance of its goal
    WALL = "wall"  # a wall stopped it
    ROBOT = "robot"  # a robot stopped it
    SIGHT = "sight"  # a link it must keep was about to break
    STUCK = "stuck"  # it stopped getting nearer (or ran out of steps, or backed off a neck)
    INERT = "inert"  # a body that answers nobody stopped it: a dead robot (8.1.4)


@dataclass(frozen=True)
class DriveResult:
    status: DriveStatus
    travelled: float  # straight-line displacement from the start (odometry)
    wall_sensors: tuple[int, ...]  # indices of touch sensors that hit a wall
    touched: tuple[int, ...] = ()  # ids of the robots it touched (a touched robot can be asked who it is)
    walled: bool = False  # a wall deflected or held the robot on the way (wall follower)
    stalled: bool = False  # a wall held it short of its goal: it stopped progressing against it
    rounded: bool = False  # after stalling it followed the wall and got closer to the goal (Bug2)
    path: tuple[Point, ...] = ()  # where it went (wall follower): start, a point every R, the end
    turned: float = 0.0  # (wall follower) the most the wall it followed turned away from it (rad)
    wall_track: tuple[Point, ...] = ()  # (wall follower) where it pressed on the wall it followed
