"""Steering round resting bodies: a robot stopped head-on by a body that is not moving itself
turns along that body's tangent, toward its target's side, as a real robot steering on its touch
sensors does (a resting or dead robot in the way is gone round)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from swarmphys.control.goals import unit
from swarmphys.control.mover import Mover
from swarmphys.control.rules import ROUND_BODY_BLOCKED

__all__ = ["Steering"]

Point = tuple[float, float]


class Steering:
    """The velocity commands of one drive (a push or a route home); it remembers the side it
    first chose round each body, so that it does not dither in front of it."""

    def __init__(self, m: Mover) -> None:
        self.m = m
        self._side: dict[tuple[int, int], int] = {}  # (robot, body it goes round) -> side

    def command(self, rid: int, p: Point, target: Point, movers: Mapping[int, Point] | None) -> None:
        """Velocity toward target; with `movers` given (the robots driven at the same time), a
        robot held by a body that is not one of them goes round it."""
        w = self.m.world
        v = self.m.robot.velocity_toward(p, target, w.dt)
        w.set_velocity(rid, *v)
        if movers is None:
            return
        press = w.pressed(rid)
        want = math.hypot(*v)
        if press is None or press.kind != "robot" or press.other in movers:
            return
        if math.hypot(*w.velocity(rid)) >= ROUND_BODY_BLOCKED * want:
            return
        c = w.position(press.other)
        nx, ny, _ = unit(c, p)
        tx, ty = -ny, nx
        side = self._side.get((rid, press.other))
        if side is None:  # keep the side first chosen: no dithering in front of the body
            side = 1 if tx * (target[0] - p[0]) + ty * (target[1] - p[1]) >= 0 else -1
            self._side[(rid, press.other)] = side
        w.set_velocity(rid, side * tx * want, side * ty * want)
