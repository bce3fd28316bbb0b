"""What a robot perceives: neighbour ids and bearings from its omnidirectional camera (7.2).

This module is the boundary between truth and algorithm: it reads true positions from the
world and hands the algorithms only bearings in each robot's own frame, never coordinates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.detection import EventReading
from swarmphys.world.events import Event
from swarmphys.world.physics import World

__all__ = ["Camera", "EventSensor", "Perception", "wrap_angle"]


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


class EventSensor:
    """What robots sense of an event (7.6.1, 8.3): the intensity at their own place and, through
    the camera, the bearings of the event (within r_v, in line of sight) and of their neighbours.

    Noise is optional: every bearing gets a Gaussian error of `bearing_noise` rad, every
    intensity a relative Gaussian error of `intensity_noise` (a reading never turns negative).
    """

    def __init__(
        self,
        camera: Camera,
        event: Event,
        rng: np.random.Generator,
        bearing_noise: float = 0.0,
        intensity_noise: float = 0.0,
    ) -> None:
        self.camera, self.world, self.event = camera, camera.world, event
        self.rng = rng
        self.bearing_noise, self.intensity_noise = bearing_noise, intensity_noise

    def _bearing(self, a: float) -> float:
        if self.bearing_noise > 0.0:
            a += float(self.rng.normal(0.0, self.bearing_noise))
        return wrap_angle(a)

    def intensity(self, rid: int) -> float:
        f = self.event.intensity(self.world.position(rid))
        if f > 0.0 and self.intensity_noise > 0.0:
            f *= max(1e-6, 1.0 + float(self.rng.normal(0.0, self.intensity_noise)))
        return f

    def event_bearing(self, rid: int) -> float | None:
        p, e = self.world.position(rid), self.event.at
        if math.dist(p, e) >= self.camera.visibility or not self.world.line_of_sight(p, e):
            return None
        return self._bearing(math.atan2(e[1] - p[1], e[0] - p[0]) - self.world.angle(rid))

    def reading(self, rid: int) -> EventReading:
        bearings = {o: self._bearing(b) for o, b in self.camera.perceive(rid).bearings.items()}
        return EventReading(rid, self.intensity(rid), self.event_bearing(rid), bearings)
