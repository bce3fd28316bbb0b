"""A car following its route: the control law (7.6.2 / A.2) leg by leg, with a look ahead.

The car knows its pose from odometry (in the leader's frame) and its route's waypoints in the
same frame. It drives each waypoint with the chosen law and takes the next one when it comes
within `switch` of it; the last one is its target, where it stops as the law does (below L).

Beyond the thesis (whose law ignores walls, 10.2): before each step the car looks along the
path the law's command would drive in the next `horizon` seconds (eq. 7.3 predicted, in its own
frame). If its body would come closer than `margin` to a wall or another body (or closer than
it already is), it manoeuvres instead, in the strokes of a K-turn: full lock toward the
waypoint going forward, the opposite lock going backward, each stroke held until it is
blocked in turn or the car faces its waypoint. When only cars with the right of way are in
the way it waits for them; a target inside a turning circle is backed away from first.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.control.car_law import LawParams, Odometry, control
from swarmphys.scenario.spec import DispatchParams

__all__ = ["CarFollower", "Look", "car_model", "law_params", "least_gap"]

Point = tuple[float, float]
Look = Callable[[Sequence[Point]], float]  # smallest gap along points in the car's own frame


def car_model(radius: float, d: DispatchParams) -> FrontWheeledCar:
    """The car (Table 7.1) a robot of this radius becomes in a scenario's dispatch."""
    return FrontWheeledCar.for_robot(
        radius,
        wheelbase=d.wheelbase,
        max_steer_deg=d.max_steer,
        max_steer_rate_deg=d.max_steer_rate,
        max_speed=d.max_speed,
        max_reverse=d.max_reverse,
    )


def least_gap(look: Look, margin: float, wheelbase: float) -> float:
    """The smallest gap a path may keep by `look`: the margin, or the gap the car already has
    where that is less (it may not get closer than it is), less a hair of rounding."""
    return min(margin, look([(0.0, 0.0)])) - 1e-3 * wheelbase


def law_params(model: FrontWheeledCar, d: DispatchParams) -> LawParams:
    """The constants of the control law for this car and the scenario's dispatch gains."""
    return LawParams(model.wheelbase, model.max_speed, model.max_reverse, d.k_v, d.k_o, d.b, d.epsilon)


class CarFollower:
    """One car following its route: the law leg by leg, the look-ahead guard, the K-turn strokes."""

    def __init__(
        self,
        model: FrontWheeledCar,
        law: str,
        params: LawParams,
        route: Sequence[Point],
        *,
        switch: float,
        dt: float,
        horizon: float = 0.8,
        margin: float = 0.0,
        face: float = math.radians(25.0),
    ) -> None:
        self.model, self.law, self.params = model, law, params
        self.route = list(route)
        self.switch, self.dt, self.horizon, self.margin, self.face = switch, dt, horizon, margin, face
        self.stroke_horizon = 3 * dt
        self.leg = 0
        self.stroke = 0  # 0: the law drives; +1 / -1: a forward / backward stroke of a K-turn
        self.strokes = 0  # strokes begun so far (how often the look ahead overruled the law)
        self.waits = 0  # steps spent waiting for a car with the right of way
        self.near_time = 0.0  # seconds spent close to the target without arriving

    def reroute(self, route: Sequence[Point]) -> None:
        """Follow a new route (same target) from its first waypoint."""
        self.route, self.leg, self.stroke = list(route), 0, 0

    @property
    def target(self) -> Point:
        return self.route[self.leg]

    @property
    def last_leg(self) -> bool:
        return self.leg == len(self.route) - 1

    def arrived(self, o: Odometry) -> bool:
        """On the last leg, within L of the target and (nearly) stopped: where the law comes to rest."""
        near = math.dist((o.x, o.y), self.target) < self.model.wheelbase
        return self.last_leg and near and (abs(o.speed) < 0.05 * self.model.max_speed or self.law == "rough")

    def command(
        self,
        o: Odometry,
        gamma: float,
        look: Look | None = None,
        look_past: Look | None = None,
        pressed: bool = False,
    ) -> tuple[float, float]:
        """(v, omega) for this step. `look` (None: no guard) gives the smallest gap along a path;
        `look_past` the same with the cars this one gives way to left out: when only they are in
        the way, it waits for them instead of manoeuvring. `pressed`: a touch sensor reported
        that the last command pushed against something (the look missed it); the car turns
        the other way round."""
        if not self.last_leg and math.dist((o.x, o.y), self.target) < self.switch:
            self.leg += 1
        v, omega = control(self.law, o, self.target, self.params)
        m = self.model
        d = math.dist((o.x, o.y), self.target)
        dtheta = math.remainder(math.atan2(self.target[1] - o.y, self.target[0] - o.x) - o.theta, 2 * math.pi)
        turn = 1.0 if dtheta >= 0.0 else -1.0
        # A target inside a turning circle cannot be reached going forward: the law orbits it for
        # ever (a limit cycle the open-field grid of Figs. 8.15 / 8.16 never meets, but a car
        # that had to give way or back out can). Circling near it for longer than a lap and a
        # half, the car backs off in a stroke and comes in again.
        near = self.last_leg and d < 2.0 * m.min_turn_radius + m.wheelbase
        self.near_time = self.near_time + self.dt if near else 0.0
        if self.stroke == 0 and self.near_time > 3.0 * math.pi * m.min_turn_radius / m.max_speed:
            self.stroke, self.strokes, self.near_time = -1, self.strokes + 1, 0.0
        need = -math.inf if look is None else least_gap(look, self.margin, m.wheelbase)

        def safe(speed: float, steer_goal: float, horizon: float) -> bool:
            return (
                look is None or speed == 0.0 or look(self._predict(gamma, steer_goal, speed, horizon)) >= need
            )

        steer_goal = m.steer(gamma, m.limit(v, omega)[1], self.dt)
        law_ok = safe(v, steer_goal, self.horizon) and not (pressed and self.stroke == 0)
        if pressed and self.stroke != 0:
            self.stroke, self.strokes = -self.stroke, self.strokes + 1
        if not law_ok and look_past is not None and not pressed:
            ahead = self._predict(gamma, steer_goal, v, self.horizon)
            if look_past(ahead) >= least_gap(look_past, self.margin, m.wheelbase):
                self.waits += 1
                return 0.0, omega  # only a car with the right of way is in the way: wait for it
        if self.stroke != 0 and abs(dtheta) < self.face and law_ok:
            self.stroke = 0  # facing the waypoint with the way clear: the law drives again
        if self.stroke == 0:
            if law_ok:
                return v, omega
            self.stroke, self.strokes = 1, self.strokes + 1
        # a stroke can stop at once (v is an input), so it looks only a few steps ahead
        for speed, goal in self._strokes(self.stroke, turn):
            if safe(speed, goal, self.stroke_horizon):
                self.stroke = 1 if speed > 0.0 else -1
                return speed, (goal - gamma) / self.dt
        return 0.0, (turn * m.max_steer - gamma) / self.dt  # boxed in: stand still, steer

    def _strokes(self, stroke: int, turn: float) -> list[tuple[float, float]]:
        """(speed, steering goal) of the strokes to try, best first: the current way with the lock
        that turns the heading toward the waypoint (forward: toward it, backward: away), the
        other way likewise, then straight either way, then the other locks; half speed. A car
        that cannot reverse has no backward strokes."""
        m = self.model
        fwd, back = 0.5 * m.max_speed, -0.5 * m.max_reverse
        lock = turn * m.max_steer
        ways = [(fwd, lock), (back, -lock)] if stroke >= 0 else [(back, -lock), (fwd, lock)]
        ways += [(fwd, 0.0), (back, 0.0), (fwd, -lock), (back, lock)]
        return [(v, g) for v, g in ways if v != 0.0]

    def _predict(self, gamma: float, steer_goal: float, v: float, horizon: float) -> list[Point]:
        """Where the body would be over `horizon` seconds at speed v, steering to `steer_goal` as
        fast as it can and holding it there (in the car's own frame)."""
        s = CarState(0.0, 0.0, 0.0, gamma)
        pts = []
        n = max(1, round(horizon / self.dt))
        for k in range(1, n + 1):
            s = self.model.step(s, v, (steer_goal - s.gamma) / self.dt, self.dt)
            if k % 3 == 0 or k == n:  # a look every third step: 0.1 s apart, 0.1 units at full speed
                pts.append((s.x, s.y))
        return pts
