"""What a robot perceives: neighbour ids and bearings from its omnidirectional camera (7.2).

This module is the boundary between truth and algorithm: it reads true positions from the
world and hands the algorithms only bearings in each robot's own frame, never coordinates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .world import World

__all__ = ["Camera", "Perception", "wrap_angle"]


def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi) (7.2.1)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Perception:
    """One robot's view: bearing (robot frame, rad, counter-clockwise) of each neighbour id.

    7.2.1 measures theta_ij clockwise; counter-clockwise here is a sign convention only (the
    side of an edge, eq. of Fig. 8.4, flips with it consistently)."""

    robot: int
    bearings: dict[int, float]


class Camera:
    """Bearing-only camera of range r_v: neighbours are closer than r_v with no wall between (7.2).

    With `noise` > 0 every bearing it measures gets an independent Gaussian error of that
    standard deviation (radians), drawn from `rng`; with 0 it draws nothing and is exact.
    """

    def __init__(
        self, world: World, visibility: float, noise: float = 0.0, rng: np.random.Generator | None = None
    ) -> None:
        self.world = world
        self.visibility = float(visibility)
        self.noise = float(noise)
        self.rng = rng if rng is not None else np.random.default_rng()

    def neighbours(self, rid: int) -> list[int]:
        """Ids of the robots rid sees (sorted, for reproducibility)."""
        p = self.world.position(rid)
        out = [
            o
            for o in self.world.robots_within(p, self.visibility)
            if o != rid and self.world.line_of_sight(p, self.world.position(o))
        ]
        out.sort()
        return out

    def perceive(self, rid: int) -> Perception:
        px, py = self.world.position(rid)
        heading = self.world.angle(rid)
        bearings = {}
        for o in self.neighbours(rid):
            ox, oy = self.world.position(o)
            bearings[o] = wrap_angle(math.atan2(oy - py, ox - px) - heading)
        if self.noise > 0.0 and bearings:
            errors = self.rng.normal(0.0, self.noise, len(bearings))
            bearings = {
                o: wrap_angle(x + e) for (o, x), e in zip(bearings.items(), errors.tolist(), strict=True)
            }
        return Perception(rid, bearings)
