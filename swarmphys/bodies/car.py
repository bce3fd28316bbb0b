"""The front-wheeled car of 7.5.2 (eq. 7.3): a disc robot's body driven by car kinematics.

State (x, y, theta, gamma), inputs v (signed speed) and omega (steering rate):
x' = v cos theta, y' = v sin theta, gamma' = omega, theta' = v tan(gamma) / L, with
|gamma| <= gamma_max, |omega| <= omega_max and v in [-v_BACK, v_FOR]. The body is the robot's
own disc (it keeps its size and its touch sensors); each physics step the car integrates
eq. 7.3 and commands the body's velocity through the world, so walls and robots stop it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarmphys.world.physics import World

__all__ = ["Car", "CarState", "FrontWheeledCar"]


@dataclass(frozen=True)
class CarState:
    x: float
    y: float
    theta: float  # heading (rad, counter-clockwise from +x)
    gamma: float = 0.0  # steering angle (rad)


def _sinc(a: float) -> float:
    return 1.0 - a * a / 6.0 if abs(a) < 1e-6 else math.sin(a) / a


@dataclass(frozen=True)
class FrontWheeledCar:
    """The car model: wheelbase L, steering and speed limits (7.5, 7.5.2, Table 7.1)."""

    wheelbase: float  # L
    max_steer: float  # gamma_max (rad)
    max_steer_rate: float  # omega_max (rad/s)
    max_speed: float  # v_FOR^MAX
    max_reverse: float  # |v_BACK^MAX| (>= 0; 0 means the car cannot reverse)

    @classmethod
    def for_robot(
        cls,
        radius: float,
        *,
        wheelbase: float | None = None,
        max_steer_deg: float = 40.0,
        max_steer_rate_deg: float = 120.0,
        max_speed: float | None = None,
        max_reverse: float | None = None,
    ) -> FrontWheeledCar:
        """A car that fits a disc of this radius: unset lengths and speeds scale with R
        (L = 1.5 R, v_FOR = 4 R/s, v_BACK = v_FOR / 2), so any robot size behaves alike."""
        v_for = 4.0 * radius if max_speed is None else max_speed
        return cls(
            wheelbase=1.5 * radius if wheelbase is None else wheelbase,
            max_steer=math.radians(max_steer_deg),
            max_steer_rate=math.radians(max_steer_rate_deg),
            max_speed=v_for,
            max_reverse=0.5 * v_for if max_reverse is None else max_reverse,
        )

    @property
    def min_turn_radius(self) -> float:
        return self.wheelbase / math.tan(self.max_steer)

    def limit(self, v: float, omega: float) -> tuple[float, float]:
        """The inputs the car can realise: speed within [-v_BACK, v_FOR], |omega| <= omega_max."""
        v = min(max(v, -self.max_reverse), self.max_speed)
        return v, min(max(omega, -self.max_steer_rate), self.max_steer_rate)

    def steer(self, gamma: float, omega: float, dt: float) -> float:
        """gamma after one step of gamma' = omega, held within |gamma| <= gamma_max."""
        return min(max(gamma + omega * dt, -self.max_steer), self.max_steer)

    def move(self, s: CarState, v: float, dt: float) -> CarState:
        """Eq. 7.3 over dt with v and gamma held: the exact arc of radius L / tan(gamma)."""
        dtheta = v * math.tan(s.gamma) / self.wheelbase * dt
        chord = v * dt * _sinc(0.5 * dtheta)  # chord of the arc, along the mid-step heading
        mid = s.theta + 0.5 * dtheta
        return CarState(s.x + chord * math.cos(mid), s.y + chord * math.sin(mid), s.theta + dtheta, s.gamma)

    def step(self, s: CarState, v: float, omega: float, dt: float) -> CarState:
        """One control step: limit the inputs, steer (zero-order hold), then drive the arc."""
        v, omega = self.limit(v, omega)
        return self.move(CarState(s.x, s.y, s.theta, self.steer(s.gamma, omega, dt)), v, dt)


class Car:
    """A robot of the world driven as a front-wheeled car: the body's pose is (x, y, theta),
    gamma lives here. `command` before a world step, `settle` after it."""

    def __init__(self, world: World, rid: int, model: FrontWheeledCar, gamma: float = 0.0) -> None:
        self.world, self.rid, self.model = world, rid, model
        self.gamma = gamma
        self.speed = 0.0  # signed speed realised in the last step
        self._start: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._dtheta = 0.0
        self._chord = 0.0

    def state(self) -> CarState:
        x, y = self.world.position(self.rid)
        return CarState(x, y, self.world.angle(self.rid), self.gamma)

    def command(self, v: float, omega: float) -> None:
        """Steer, then set the body's velocity to this step's arc chord (the world's swept cut
        stops it at a wall or a body)."""
        w, m = self.world, self.model
        v, omega = m.limit(v, omega)
        self.gamma = m.steer(self.gamma, omega, w.dt)
        s = self.state()
        nxt = m.move(s, v, w.dt)
        self._start = (s.x, s.y, s.theta)
        self._dtheta = nxt.theta - s.theta
        dx, dy = nxt.x - s.x, nxt.y - s.y
        self._chord = math.hypot(dx, dy) * (1.0 if v >= 0 else -1.0)
        w.set_velocity(self.rid, dx / w.dt, dy / w.dt)

    def settle(self) -> None:
        """After the step: turn the body by the share of the arc it really drove (a car
        stopped by a wall does not turn on the spot: theta' = v tan(gamma) / L, v realised)."""
        x0, y0, th0 = self._start
        x, y = self.world.position(self.rid)
        if self._chord != 0.0:
            mid = th0 + 0.5 * self._dtheta
            along = (x - x0) * math.cos(mid) + (y - y0) * math.sin(mid)  # signed, along the chord
            share = min(max(along / abs(self._chord) * math.copysign(1.0, self._chord), 0.0), 1.0)
        else:
            along, share = 0.0, 0.0
        self.world.set_angle(self.rid, th0 + share * self._dtheta)
        self.speed = along / self.world.dt
