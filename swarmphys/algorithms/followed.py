"""(swarmphys) Walls a slot's robot has already followed. A second chance is a wall-following
drive from where a wall stopped the first drive (`control.wall_follow`): it follows the wall
both ways until it is `far` farther from its goal than where it stalled. When the same robot,
from the same slot, has already followed that stretch of wall at least that far both ways, and
the wall never turned away from it (no door frame or corner it could have rounded), the drive
would pass only where it has been and drive back: the item closes unrun (beyond the thesis;
its 9.3 narrow passages, left as future work in 11.2).

Everything here is the robot's own odometry, in its own odometric frame (`Trace`): where its
first drive stopped, its goal, the wall points of its earlier drives. No bearing of another
robot and no world point enters it."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from swarmphys.algorithms.items import Item, Trace

__all__ = ["FOLLOWED_TOL", "STRAIGHT_TURN", "FollowedWalls", "covers"]

Vector = tuple[float, float]

# (R) a stop this close to a point of a followed wall lies on that wall: the wall follower
# records a point every R while it presses on the wall it follows (and where it turns round),
# so consecutive points are about R apart
FOLLOWED_TOL = 2.0
# (rad) a followed wall that turned away from the follower by this much anywhere (half the wall
# follower's CONVEX_TURN: it leaves a wall that turned by that much once nearer its goal) may
# have a door or a corner another goal would have led it through: it is not remembered
STRAIGHT_TURN = math.pi / 6


def covers(tracks: Sequence[Sequence[Vector]], stall: Trace, far: float, tol: float) -> bool:
    """Would a wall-following drive from `stall.stop` toward `stall.aim` follow only wall that
    `tracks` (the wall points of earlier drives, same frame) already followed? The points joined
    to the stop, each within `tol` of the one before, must reach on each side of the line from
    the stop to the goal a point `far` farther from the goal than the stop (less `tol`): the
    drive gives up there."""
    px, py = stall.stop
    gx, gy = stall.aim
    reach = stall.distance + far - tol
    rest = [q for t in tracks for q in t]
    front = [stall.stop]
    sides: set[float] = set()
    while front:  # a flood from the stop through the points within tol of one already joined
        qx, qy = front.pop()
        near = [r for r in rest if math.hypot(r[0] - qx, r[1] - qy) <= tol]
        if not near:
            continue
        rest = [r for r in rest if math.hypot(r[0] - qx, r[1] - qy) > tol]
        for rx, ry in near:
            if math.hypot(rx - gx, ry - gy) >= reach:
                sides.add(math.copysign(1.0, (gx - px) * (ry - py) - (gy - py) * (rx - px)))
        if len(sides) == 2:
            return True
        front += near
    return False


@dataclass
class FollowedWalls:
    """Per slot, the walls its robot followed on second chances that placed nothing, and where
    the first drives of its items a wall stopped stalled. A slot's memory is one robot's
    (odometry is the robot's own): another robot following from the slot starts it afresh."""

    far: float  # (m) how much farther from its goal a wall follower goes before it gives up
    tol: float  # (m) FOLLOWED_TOL R
    tracks: dict[int, tuple[int, list[tuple[Vector, ...]]]] = field(default_factory=dict)
    stalls: dict[int, dict[Item, Trace]] = field(default_factory=dict)  # slot -> item -> trace
    skipped: int = 0  # second chances closed unrun

    def stalled(self, item: Item, slot: int, trace: Trace) -> bool:
        """A wall stopped `item`'s first drive, driven from `slot`. True (counted in `skipped`)
        when its robot has already followed all the wall its second chance would follow."""
        if self._covers(slot, trace):
            self.skipped += 1
            return True
        self.stalls.setdefault(slot, {})[item] = trace
        return False

    def followed(self, slot: int, trace: Trace, waiting: Callable[[Item], bool]) -> list[Item]:
        """A second chance driven from `slot` placed nothing: its wall is remembered (unless the
        wall turned away from it, STRAIGHT_TURN, or it touched none), and the items of `slot`
        still `waiting` for their second chance whose wall it completes are returned (counted
        in `skipped`): they close unrun."""
        if not trace.track or trace.turned >= STRAIGHT_TURN:
            return []
        held = self.tracks.get(slot)
        if held is None or held[0] != trace.robot:
            held = self.tracks[slot] = (trace.robot, [])
        held[1].append(trace.track)
        mine = {item: t for item, t in self.stalls.get(slot, {}).items() if waiting(item)}
        done = [item for item, t in mine.items() if self._covers(slot, t)]
        self.stalls[slot] = {item: t for item, t in mine.items() if item not in done}
        self.skipped += len(done)
        return done

    def _covers(self, slot: int, trace: Trace) -> bool:
        """Has the robot of `trace` followed, from `slot`, all the wall a drive from its stop
        toward its goal would follow?"""
        held = self.tracks.get(slot)
        return held is not None and held[0] == trace.robot and covers(held[1], trace, self.far, self.tol)

    def forget(self) -> None:
        """Everything: a robot failed, and a wall that robots saw all along may now lead to a
        place nobody sees (a followed wall also stood for "no edge of coverage along it")."""
        self.tracks.clear()
        self.stalls.clear()

    def also(self, item: Item, slot: int, waiting: Callable[[Item], bool]) -> tuple[Trace, ...]:
        """Where the first drives of the other items of `slot` still `waiting` for their second
        chance stalled: `item`'s wall follower goes on while any of their goals would keep a
        follower of theirs going, so that its wall, if it leads nowhere, closes them too."""
        mine = self.stalls.get(slot, {})
        return tuple(t for other, t in mine.items() if other != item and waiting(other))
