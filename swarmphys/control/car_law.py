"""Control laws that drive a front-wheeled car to a point (7.6.2 and appendix A).

Both laws map what the car knows of itself (its pose and rates in a frame it shares with the
target, here the leader's) to the inputs (v, omega) of eq. 7.3:

- "rough" (A.2): v = k_v d, theta'* = (x' (y* - y) - y' (x* - x)) / d^2 (the rate of the
  line of sight to the target), omega = k_o (theta'* - theta'). It steers the heading at the
  line-of-sight rate only, so a car that starts misaligned keeps its offset and circles.
- "heuristic" (7.6.2, A.2): the same with a reverse sign s, the converging factor c and the
  stop rule below L. Read as printed, three formulas are wrong; the fixes are marked below.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

__all__ = [
    "LAWS",
    "LawParams",
    "Odometry",
    "control",
    "converging_factor",
    "heuristic",
    "reverse_sign",
    "rough",
]

Point = tuple[float, float]


@dataclass(frozen=True)
class LawParams:
    """The constants of Table 7.1."""

    wheelbase: float  # L
    max_speed: float  # v_FOR^MAX
    max_reverse: float  # |v_BACK^MAX|
    k_v: float = 1.0
    k_o: float = 5.0
    b: float = 0.5
    epsilon: float = 0.01
    hysteresis: float = math.radians(10.0)  # of the reverse decision (see reverse_sign)


@dataclass(frozen=True)
class Odometry:
    """The car's own estimate of its pose and rates (x', y', theta' are "observable", A.1)."""

    x: float
    y: float
    theta: float
    vx: float = 0.0
    vy: float = 0.0
    theta_dot: float = 0.0
    speed: float = 0.0  # signed speed along the heading


def _wrap(a: float) -> float:
    """An angle in (-pi, pi]."""
    a = math.remainder(a, 2.0 * math.pi)
    return math.pi if a == -math.pi else a


def reverse_sign(
    dtheta: float, max_speed: float, max_reverse: float, moving: float = 0.0, hysteresis: float = 0.0
) -> int:
    """s of eq. A.5: -1 (drive backward) only when the target lies in the blind cone behind the car.

    With eta = 1 + v_BACK / v_FOR (v_BACK <= 0) the critical angle is theta_s = (1 + eta) pi / 2.
    A.5 as printed, sign(|dtheta| - pi/2 - eta pi/2) = sign(|dtheta| - theta_s), is -1 for a car
    that faces its target (dtheta = 0) and +1 for one that has it straight behind: backwards.
    The physically sensible reading, and what Fig. A.1 draws, reverses inside the cone
    |dtheta| > theta_s; a car that cannot reverse (v_BACK = 0, theta_s = pi) never does.

    `moving` (the car's signed speed) adds a hysteresis band the thesis does not have: a car
    already going one way keeps going until |dtheta| is `hysteresis` past theta_s. Without it a
    car that starts at |dtheta| = theta_s flips direction every step (each step's motion pushes
    |dtheta| back across theta_s before the steering has moved) and never gets anywhere.
    """
    if max_reverse <= 0.0:
        return 1
    eta = 1.0 - max_reverse / max_speed
    theta_s = (1.0 + eta) * math.pi / 2.0
    if moving > 0.0:
        theta_s += hysteresis
    elif moving < 0.0:
        theta_s -= hysteresis
    return -1 if abs(dtheta) > theta_s else 1


def converging_factor(p_prime: float, epsilon: float) -> float:
    """c of 7.6.2 item 5 as a function of p' (the cosine between heading and target direction).

    The printed third branch, 1 / |p^2 - |p'||, mixes p and p'; read as 1 / |p'^2 - |p'||
    = 1 / (|p'| (1 - |p'|)) it meets the second branch (4) at |p'| = 1/2 and grows toward the
    first (1 / epsilon) as p' -> 0, so c is continuous; it is capped at 1 / epsilon.
    """
    a = abs(p_prime)
    if a == 0.0:
        return 1.0 / epsilon
    if a > 0.5:
        return 4.0
    return min(1.0 / epsilon, 1.0 / (a * (1.0 - a)))


def _los_rate(o: Odometry, dx: float, dy: float, d: float) -> float:
    """(x' (y* - y) - y' (x* - x)) / d^2: the turn rate of the line of sight (A.1)."""
    return (o.vx * dy - o.vy * dx) / (d * d)


def heuristic(o: Odometry, target: Point, p: LawParams) -> tuple[float, float]:
    """The law of 7.6.2 with the reverse sign, the converging factor and the stop rule."""
    dx, dy = target[0] - o.x, target[1] - o.y
    d = math.hypot(dx, dy)
    dtheta = _wrap(math.atan2(dy, dx) - o.theta)
    s = reverse_sign(dtheta, p.max_speed, p.max_reverse, o.speed, p.hysteresis)
    # item 3: (1 - b) |velocity| below L; the sign of the motion is kept (the printed norm would
    # turn a car that is backing in onto its target into one driving forward for a step).
    v = s * p.k_v * d if d >= p.wheelbase else (1.0 - p.b) * o.speed
    cos_dtheta = math.cos(dtheta)  # p = <w_veh, w*>
    p_prime = 0.0 if cos_dtheta < 0.0 and s == -1 else cos_dtheta
    c = converging_factor(p_prime, p.epsilon)
    theta_dot_star = c * _los_rate(o, dx, dy, d) if d >= p.b * p.wheelbase and d > 0 else 0.0
    # item 7: omega = k_o (theta'* - theta'). theta' = v tan(gamma) / L grows with gamma only
    # when v > 0: backing up, the printed feedback would steer the wrong way and run gamma
    # into its stop, so the feedback takes the sign of the motion.
    direction = math.copysign(1.0, v) if v != 0.0 else float(s)
    return v, direction * p.k_o * (theta_dot_star - o.theta_dot)


def rough(o: Odometry, target: Point, p: LawParams) -> tuple[float, float]:
    """The "rough" law of A.2 (no reverse, no converging factor): v = k_v d."""
    dx, dy = target[0] - o.x, target[1] - o.y
    d = math.hypot(dx, dy)
    theta_dot_star = _los_rate(o, dx, dy, d) if d > 0 else 0.0
    return p.k_v * d, p.k_o * (theta_dot_star - o.theta_dot)


LAWS: dict[str, Callable[[Odometry, Point, LawParams], tuple[float, float]]] = {
    "heuristic": heuristic,
    "rough": rough,
}


def control(law: str, o: Odometry, target: Point, p: LawParams) -> tuple[float, float]:
    """(v, omega) of the named law ("heuristic" or "rough")."""
    return LAWS[law](o, target, p)
