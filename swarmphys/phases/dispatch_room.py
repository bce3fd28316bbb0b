"""(beyond the thesis, whose cars ignore one another, 10.2) Making room: a car that has arrived
beside a car that is stuck drives straight along its own axis away from it, waits until that
car has gone, and drives straight back to where it stood.

A car boxed in between an obstacle and an arrived car has no stroke of a K-turn left
(`CarFollower`: every stroke would bring it nearer to something); a trade of targets does not
help when the arrived car stands behind it rather than on its way. So a car that would give up
(no nearer its waypoint for a long while, after its new routes and trades) first asks the
arrived cars it touches, once. A straight stroke out and the same stroke back leave the arrived
car where it was (it steers straight before it moves, so out and back are one line). Odometry
measures the stroke; the look ahead keeps it clear (a way back that stays taken ends it where it
stands, said in `unreached`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from swarmphys.algorithms.localisation import Pose
from swarmphys.bodies.car import FrontWheeledCar

__all__ = ["HOLD_S", "OUT", "MakeRoom", "away_sign"]

HOLD_S = 10.0  # a car making room waits at most this long for the other to go
OUT = 3.0  # how far it drives out, in robot radii (its arrival tolerance is L = 1.5 R)
_STRAIGHT = 1e-3  # steering (rad) below which a stroke counts as straight

Clear = Callable[[float], bool]  # is the way clear driving straight (+1 forward, -1 back)?


def away_sign(pose: Pose, other: tuple[float, float]) -> float:
    """+1 when driving forward takes a car at `pose` away from point `other`, else -1."""
    ahead = (pose.x - other[0]) * math.cos(pose.theta) + (pose.y - other[1]) * math.sin(pose.theta)
    return 1.0 if ahead >= 0.0 else -1.0


@dataclass
class MakeRoom:
    """An arrived car making room for car `for_car`: out `reach` metres along its own axis
    (`sign` +1 forward, -1 backward) from `home` (its pose estimate where it stood), then
    holding, then back. Only a car that can drive both ways makes room."""

    for_car: int
    sign: float
    home: Pose
    reach: float
    phase: str = "out"  # "out", "hold", "back"; then "home" (back where it stood) or "blocked"
    held: float = 0.0  # seconds held out, and then seconds the way back was taken

    def along(self, est: Pose) -> float:
        """How far out it stands along its stroke (odometry)."""
        h = self.home
        return self.sign * ((est.x - h.x) * math.cos(h.theta) + (est.y - h.y) * math.sin(h.theta))

    def command(
        self, est: Pose, gamma: float, model: FrontWheeledCar, dt: float, clear: Clear, gone: bool
    ) -> tuple[float, float]:
        """(v, omega) for this step; `phase` says when it is over ("home", or "blocked": the way
        back stayed taken for HOLD_S). `gone`: the stuck car no longer needs the room (it has
        left, or stopped)."""
        if abs(gamma) > _STRAIGHT:
            return 0.0, -gamma / dt  # straighten the wheels first: out and back on one line
        s = self.along(est)
        out = 0.5 * (model.max_speed if self.sign > 0 else model.max_reverse)
        back = 0.5 * (model.max_reverse if self.sign > 0 else model.max_speed)
        if self.phase == "out":
            if s < self.reach and not gone and clear(self.sign):
                return self.sign * out, 0.0
            self.phase = "hold"
        if self.phase == "hold":
            self.held += dt
            if not gone and self.held < HOLD_S:
                return 0.0, 0.0
            self.phase, self.held = "back", 0.0
        if s <= 1e-9:  # (odometry's rounding: the last stroke ends it exactly)
            self.phase = "home"
        elif clear(-self.sign):
            return -self.sign * min(back, s / dt), 0.0
        else:  # the way back is taken for now: wait, at most HOLD_S
            self.held += dt
            if self.held >= HOLD_S:
                self.phase = "blocked"
        return 0.0, 0.0
