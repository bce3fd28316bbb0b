"""A car on an empty floor: eq. 7.3 integrated under a control law, with no physics.

What the controller benchmark (Figs. 8.15 / 8.16) and the law's tests drive: the same
kinematics (`FrontWheeledCar.step`) and the same law the dispatch uses, without walls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.control.car_law import LawParams, Odometry, control

__all__ = ["KinematicDrive", "drive_to"]

Point = tuple[float, float]


@dataclass(frozen=True)
class KinematicDrive:
    """One drive: the trajectory (k, 4) of x, y, theta, gamma and when it first came within tolerance."""

    path: np.ndarray
    reached: bool
    time: float  # seconds until first within tolerance (nan when never)
    length: float  # path length driven until then (or in all, when never)
    reversed: bool  # the car drove backward at some point


def drive_to(
    model: FrontWheeledCar,
    law: str,
    params: LawParams,
    start: CarState,
    target: Point,
    *,
    dt: float = 1.0 / 30.0,
    time_limit: float = 60.0,
    tolerance: float | None = None,
) -> KinematicDrive:
    """Drive from start toward target until within tolerance (default: the wheelbase L) or time out."""
    tol = model.wheelbase if tolerance is None else tolerance
    s = start
    rows = [(s.x, s.y, s.theta, s.gamma)]
    vx = vy = wdot = speed = 0.0
    length, reached_at, length_at, backward = 0.0, math.nan, math.nan, False
    for k in range(round(time_limit / dt)):
        if math.dist((s.x, s.y), target) <= tol:
            reached_at, length_at = k * dt, length
            break
        o = Odometry(s.x, s.y, s.theta, vx, vy, wdot, speed)
        v, omega = control(law, o, target, params)
        nxt = model.step(s, v, omega, dt)
        dx, dy = nxt.x - s.x, nxt.y - s.y
        step_len = math.hypot(dx, dy)
        speed = math.copysign(step_len, dx * math.cos(s.theta) + dy * math.sin(s.theta)) / dt
        backward |= speed < -1e-9
        vx, vy, wdot = dx / dt, dy / dt, (nxt.theta - s.theta) / dt
        length += step_len
        s = nxt
        rows.append((s.x, s.y, s.theta, s.gamma))
    reached = not math.isnan(reached_at)
    return KinematicDrive(np.array(rows), reached, reached_at, length_at if reached else length, backward)
