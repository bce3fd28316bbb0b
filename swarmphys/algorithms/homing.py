"""What a robot computes to steer by bearings alone: the visual-homing law of 7.2.2 and the frame
algebra of bearings passed between robots.

The law is the gradient of the bearing-only homing cost of Tron and Daniilidis (ICRA 2014),
phi(x) = sum_j (d_j - (x_j - x) . u_j*), which the thesis writes v^i = K sum_j (theta_des - theta)
(7.2.2): its negative gradient, v = sum_j (u_j - u_j*), needs no distance, only the unit bearing
vectors u_j the camera measures and the desired ones u_j*, all in the robot's own frame. phi is
convex and zero only at the goal when at least two landmarks are not collinear with the goal; with
all landmarks on one line through the goal every point of that line has the same bearings, and the
robot cannot home (`determined`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from swarmphys.algorithms.angles import wrap_angle

__all__ = [
    "MIN_SPREAD",
    "bearing_error",
    "determined",
    "frame_rotation",
    "homing_velocity",
    "in_frame",
    "side_by_sines",
    "spread",
    "unit",
]

Vector = tuple[float, float]

# Two landmarks whose desired bearings differ by less than this (or by less than this from pi)
# are collinear with the goal for homing: the bearings fix the goal along that line only to
# 1 / sin(spread) times their error, about 4 times at 15 degrees (rad).
MIN_SPREAD = math.radians(15.0)


def unit(a: float) -> Vector:
    """The unit vector of bearing a."""
    return (math.cos(a), math.sin(a))


def frame_rotation(theta_ij: float, theta_ji: float) -> float:
    """How far robot j's frame is turned from robot i's (h_j - h_i), from their mutual bearings:
    i sees j at theta_ij, j sees i at theta_ji (each in its own frame); i->j and j->i are
    opposite directions, so h_i + theta_ij = h_j + theta_ji + pi."""
    return wrap_angle(theta_ij - theta_ji + math.pi)


def in_frame(bearings: Mapping[int, float], rotation: float) -> dict[int, float]:
    """Bearings measured in a frame turned `rotation` from ours (its h - our h), in ours."""
    return {k: wrap_angle(b + rotation) for k, b in bearings.items()}


def determined(desired: Mapping[int, float], spread: float = MIN_SPREAD) -> bool:
    """Do these desired bearings fix a place? At least two landmarks not collinear with it
    (7.2.2): two of the bearing lines must cross at more than `spread`."""
    angles = list(desired.values())
    s = math.sin(spread)
    return any(abs(math.sin(a - b)) > s for k, a in enumerate(angles) for b in angles[k + 1 :])


def spread(desired: Mapping[int, float]) -> float:
    """How well these wanted bearings fix the goal in its weakest direction, against bearings
    spread evenly round it: 1 - |sum_j e^(2 i theta_j)| / n, the smallest eigenvalue of
    sum_j (I - u_j u_j^T) over n / 2 (the homing cost's curvature, landmarks at one distance).
    1 for two landmarks at right angles, 0 for landmarks on one line; a bearing error is
    1 / spread times farther off along the weak direction than across a sight line."""
    n = len(desired)
    if n == 0:
        return 0.0
    c = sum(math.cos(2.0 * a) for a in desired.values())
    s = sum(math.sin(2.0 * a) for a in desired.values())
    return max(0.0, 1.0 - math.hypot(c, s) / n)


def homing_velocity(current: Mapping[int, float], desired: Mapping[int, float]) -> tuple[Vector, int]:
    """sum_j (u_j - u_j*) over the landmarks both seen now and wanted (7.2.2), in the robot's own
    frame, and how many landmarks it used. It points toward the goal (the cost's descent)."""
    vx = vy = 0.0
    n = 0
    for k, a in current.items():
        want = desired.get(k)
        if want is None:
            continue
        vx += math.cos(a) - math.cos(want)
        vy += math.sin(a) - math.sin(want)
        n += 1
    return (vx, vy), n


def bearing_error(current: Mapping[int, float], desired: Mapping[int, float]) -> float:
    """The mean absolute bearing error over the landmarks both seen and wanted (rad); inf when
    none is shared."""
    errs = [abs(wrap_angle(a - desired[k])) for k, a in current.items() if k in desired]
    return sum(errs) / len(errs) if errs else math.inf


def side_by_sines(at_a: float, at_b: float, side_ak: float) -> float | None:
    """Triangle a-b-k from its angles at a and at b (each the difference of two bearings its
    robot measured) and the side a-k: the side a-b by the law of sines, |ab| / sin k =
    |ak| / sin b. None when the triangle is too flat for that (an angle at b or k within
    MIN_SPREAD of 0 or pi: the ratio of sines multiplies the bearings' errors)."""
    at_k = math.pi - at_a - at_b
    s = math.sin(MIN_SPREAD)
    if min(at_a, at_b, at_k) <= 0.0 or math.sin(at_b) < s or math.sin(at_k) < s:
        return None
    return side_ak * math.sin(at_k) / math.sin(at_b)
