"""The record of one test drive (7.3, 7.4): what it starts from (`Trial`) and, accepted, the
slot it made (`Placed`)."""

from __future__ import annotations

from dataclasses import dataclass

from swarmphys.algorithms.coverage import Expansion, Outcome

__all__ = ["Placed", "Trial", "also_goals"]

Point = tuple[float, float]


@dataclass(frozen=True)
class Trial:
    """A test drive about to run: its expansion, driver, the slot it leaves, its goal (and the
    goal without placement noise), the points of the slots it keeps in sight, where it starts."""

    exp: Expansion
    driver: int
    driver_slot: int
    from_base: bool
    goal: Point
    ideal: Point
    keep: list[Point]
    start: Point
    t0: float  # wall clock when it began (the physics timer)


@dataclass(frozen=True)
class Placed:
    """An accepted test drive: its expansion, the new slot and the robot holding it."""

    exp: Expansion
    slot: int
    driver: int
    outcome: Outcome
    from_base: bool
    path: tuple[Point, ...] = ()  # where a wall-following drive went (to retrace)


def also_goals(exp: Expansion, driver: int, origin: Point) -> tuple[tuple[Point, float], ...]:
    """(walls followed) The goals of the driver's other waiting second chances, from the origin
    of its odometric frame (`Deployment.origin`), each with the distance from it at which a wall
    stopped that item's first drive: odometry of the same robot only."""
    ox, oy = origin
    return tuple(((ox + t.aim[0], oy + t.aim[1]), t.distance) for t in exp.also if t.robot == driver)
