"""The coverage robot: a disc of radius R driven by a velocity command (7.2, 7.2.2).

The thesis drives robots with a bearing-based visual-homing controller and assumes it
always converges (7.2.2). Here the controller's output is a velocity toward the target set
on a DYNAMIC pymunk body every step, so walls and other bodies really stop it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

__all__ = ["DiscRobot"]


@dataclass(frozen=True)
class DiscRobot:
    """Disc robot model; `max_step` bounds the travel per physics step as a fraction of R.

    pymunk has no continuous collision detection: a body that moves more than about R in
    one step can cross a zero-thickness wall. 0.8 R per step never does. `min_travel` (a length)
    lets a tiny body move farther than that per step, so the physics steps of a drive do not
    grow without bound as R shrinks: the world's swept query stops it at every wall and body,
    and `fast` tells the controller to keep simultaneous movers from crossing each other.
    """

    radius: float
    max_step: float = 0.8
    min_travel: float = 0.0

    @property
    def fast(self) -> bool:
        """True when a step may carry the body farther than max_step * R."""
        return self.min_travel > self.max_step * self.radius

    def build(self, position: tuple[float, float], angle: float) -> tuple[pymunk.Body, pymunk.Circle]:
        body = pymunk.Body(body_type=pymunk.Body.STATIC)
        body.position = position
        body.angle = angle
        shape = pymunk.Circle(body, self.radius)
        shape.mass = 1.0  # gives mass and moment when the body is switched to DYNAMIC
        shape.friction = 0.0
        return body, shape

    def max_speed(self, dt: float) -> float:
        return max(self.max_step * self.radius, self.min_travel) / dt

    def velocity_toward(
        self, position: tuple[float, float], target: tuple[float, float], dt: float
    ) -> tuple[float, float]:
        """Velocity that reaches target without overshoot, capped at max_speed."""
        dx, dy = target[0] - position[0], target[1] - position[1]
        dist = math.hypot(dx, dy)
        if dist == 0.0:
            return (0.0, 0.0)
        speed = min(self.max_speed(dt), dist / dt)
        return (dx / dist * speed, dy / dist * speed)
