"""What a robot perceives: neighbour ids and bearings from its omnidirectional camera (7.2),
how far it has gone by odometry, and its wheels, commanded in its own frame.

This module is the boundary between truth and algorithm: it reads true positions from the
world and hands the algorithms only bearings in each robot's own frame, never coordinates; the
odometry hands a drive only its own displacement, measured in its own frame, with its error.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

from swarmphys.algorithms.angles import wrap_angle
from swarmphys.algorithms.detection import EventReading
from swarmphys.world.events import Event
from swarmphys.world.physics import World

__all__ = ["Camera", "EventSensor", "Motors", "Odometry", "Perception", "wrap_angle"]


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
        return self._bearings(rid, self.neighbours(rid))

    def look(self, rid: int, ids: Collection[int]) -> Perception:
        """The bearings of those of `ids` that rid sees now (a homing robot watches its
        landmarks, 7.2.2); the same range, occlusion and noise as `perceive`."""
        p = self.world.position(rid)
        seen = []
        for o in sorted(ids):
            if o == rid or not self.world.has_robot(o):
                continue
            q = self.world.position(o)
            if math.dist(p, q) < self.visibility and self.world.line_of_sight(p, q):
                seen.append(o)
        return self._bearings(rid, seen)

    def _bearings(self, rid: int, seen: list[int]) -> Perception:
        px, py = self.world.position(rid)
        heading = self.world.angle(rid)
        bearings = {}
        for o in seen:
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


class Odometry:
    """Wheel encoders and a gyro (7.2.2's homing robot, the wall follower's back-offs): each
    tracked robot's displacement since its drive began, in its own frame.

    With `drift` > 0 each drive's measure is off by a scale and a turn error, each drawn once per
    drive from N(0, drift^2): the error grows as drift times the distance travelled (0.01 is 1 %
    per metre). With 0 it draws nothing and is exact.
    """

    def __init__(self, world: World, drift: float = 0.0, rng: np.random.Generator | None = None) -> None:
        self.world = world
        self.drift = float(drift)
        self.rng = rng if rng is not None else np.random.default_rng()
        self._last: dict[int, tuple[float, float]] = {}
        self._est: dict[int, tuple[float, float]] = {}
        self._error: dict[int, tuple[float, float]] = {}  # (cos, sin) of the turn times the scale

    def start(self, rid: int) -> None:
        """A drive begins: the displacement counts from here."""
        self._last[rid] = self.world.position(rid)
        self._est[rid] = (0.0, 0.0)
        scale, turn = 1.0, 0.0
        if self.drift > 0.0:
            ds, dt = self.rng.normal(0.0, self.drift, 2).tolist()
            scale, turn = 1.0 + ds, dt
        self._error[rid] = (scale * math.cos(turn), scale * math.sin(turn))

    def update(self, rid: int) -> None:
        """After a physics step: add the step's motion, as the wheels measure it."""
        (x, y), (lx, ly) = self.world.position(rid), self._last[rid]
        self._last[rid] = (x, y)
        h = self.world.angle(rid)
        c, s = math.cos(h), math.sin(h)
        ox, oy = c * (x - lx) + s * (y - ly), -s * (x - lx) + c * (y - ly)  # in its own frame
        ec, es = self._error[rid]
        ex, ey = self._est[rid]
        self._est[rid] = (ex + ec * ox - es * oy, ey + es * ox + ec * oy)

    def displacement(self, rid: int) -> tuple[float, float]:
        """Where it is against where its drive began, in its own frame, as measured."""
        return self._est[rid]

    def stop(self, rid: int) -> None:
        """The drive is over."""
        for d in (self._last, self._est, self._error):
            d.pop(rid, None)


class Motors:
    """The wheels of a disc robot, commanded in the robot's own frame (7.2.2's v^i is computed
    there): the world turns the command into its own, and the robot feels, as its wheels turn,
    how much of it the walls and bodies let it do."""

    def __init__(self, world: World) -> None:
        self.world = world

    def command(self, rid: int, vx: float, vy: float) -> tuple[float, float]:
        """Drive rid at (vx, vy) in its own frame; returns what it was let do, in its own frame."""
        h = self.world.angle(rid)
        c, s = math.cos(h), math.sin(h)
        self.world.set_velocity(rid, c * vx - s * vy, s * vx + c * vy)
        wx, wy = self.world.velocity(rid)
        return (c * wx + s * wy, -s * wx + c * wy)

    def turn(self, rid: int, by: float) -> None:
        """Turn rid in place by `by` radians (a gyro-measured turn)."""
        self.world.set_angle(rid, self.world.angle(rid) + by)
