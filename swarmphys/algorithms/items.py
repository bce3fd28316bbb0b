"""What the coverage planner works on: the open items of Algorithm 1 (fence sides F1, angular
gaps F0, 8.1.2-8.1.4), the expansion it asks for, and the drive's outcome it is told."""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarmphys.algorithms.placement import Drive

__all__ = ["EdgeItem", "Expansion", "GapItem", "Item", "Outcome", "Trace", "item_order", "zone"]

Vector = tuple[float, float]


@dataclass(frozen=True, order=True)
class EdgeItem:
    """Side `side` (+1 left of a->b, a < b) of the 1-simplex {a, b}: a fence side (F1)."""

    a: int
    b: int
    side: int


@dataclass(frozen=True, order=True)
class GapItem:
    """Direction m * 2 pi / N_a counter-clockwise from neighbour `ref` (or from a random start
    when the node has no neighbour) out of node `node`: expansion from {i} in F0 (8.1.4)."""

    node: int
    ref: int
    m: int


Item = EdgeItem | GapItem


@dataclass(frozen=True)
class Trace:
    """What a driver's odometry tells of its drive, in the robot's own odometric frame: where it
    stopped and the goal it aimed at; for a wall-following drive also where it pressed on the wall
    it followed (a point every R, and where it turned round) and the most that wall turned away
    from it (rad: the convex corner of a door frame or a pillar; a room's inner corners turn
    toward it). Made by `Deployment.trace`."""

    robot: int
    stop: Vector
    aim: Vector
    track: tuple[Vector, ...] = ()
    turned: float = 0.0

    @property
    def distance(self) -> float:
        """How far from the goal it aimed at the drive stopped."""
        return math.hypot(self.aim[0] - self.stop[0], self.aim[1] - self.stop[1])


@dataclass(frozen=True)
class Expansion:
    """One deployment the planner asks for: drive `drive`, then push along `path`."""

    item: Item
    path: tuple[int, ...]  # slots from a base station to the driver's slot
    drive: Drive
    keep: tuple[int, ...]  # slots whose links must hold during the drive
    follow: int = 0  # swarmphys: follow a wall that holds the drive short (+1 on the left, -1 right)
    # (swarmphys, walls followed) where the first drives of the driver's other items waiting for
    # their second chance stopped, and their goals: a second chance follows its wall on while a
    # follower toward any of those goals would still go on
    also: tuple[Trace, ...] = ()


@dataclass(frozen=True)
class Outcome:
    """How a drive ended, as the robot's own sensors tell it."""

    status: str  # "arrived", "wall", "robot", "sight" (a link was about to break), "stuck" or "inert"
    room: bool  # the body left its start by at least two diameters (room for a new robot, 7.4)
    wall_touches: tuple[float, ...] = ()  # touch-sensor bearings (driver frame) that hit a wall
    stalled: bool = False  # (a second chance) a wall held the drive short of its goal
    seen: tuple[int, ...] = ()  # (a second chance) slots it sees at the end (robots; the place it left)
    # (a first drive a wall stopped; all in the driver's frame where it stopped) the robots it sees
    # there (slot, bearing), and the bearings of its goal and of the place it started from (odometry)
    view: tuple[tuple[int, float], ...] = ()
    goal: float | None = None
    home: float | None = None
    trace: Trace | None = None  # (swarmphys) a drive a wall stopped, or a second chance: odometry


def item_order(item: Item) -> tuple[int, int, int, int]:
    """Fence sides before gap probes, then by their fields (a deterministic order)."""
    if isinstance(item, EdgeItem):
        return (0, item.a, item.b, item.side)
    return (1, item.node, item.ref, item.m)


def zone(exp: Expansion) -> tuple[int, ...]:
    """The robots a test drive involves: its driver and the slots it keeps in sight."""
    return (exp.path[-1], *exp.keep)
