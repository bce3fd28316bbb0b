"""The control laws of 7.6.2 / A.2: the reverse sign, the converging factor, the steering sign
when backing up, and where each law gets a car (no walls)."""

from __future__ import annotations

import itertools
import math

import pytest

from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.control.car_kinematic import drive_to
from swarmphys.control.car_law import (
    LawParams,
    Odometry,
    converging_factor,
    heuristic,
    reverse_sign,
    rough,
)

R = 0.25
MODEL = FrontWheeledCar.for_robot(R)
PARAMS = LawParams(MODEL.wheelbase, MODEL.max_speed, MODEL.max_reverse)


def printed_a5(dtheta: float, v_for: float, v_back: float) -> int:
    """Eq. A.5 exactly as printed (v_back <= 0): sign(|dtheta| - pi/2 - (1 + v_back/v_for) pi/2)."""
    return 1 if abs(dtheta) - math.pi / 2 - (1 + v_back / v_for) * math.pi / 2 >= 0 else -1


def test_printed_sign_formula_backs_away_from_a_target_ahead() -> None:
    """The reason for the reading we use: as printed, a car facing its target reverses."""
    assert printed_a5(0.0, 1.0, -0.5) == -1 and printed_a5(math.pi, 1.0, -0.5) == 1
    assert reverse_sign(0.0, 1.0, 0.5) == 1
    assert reverse_sign(math.pi, 1.0, 0.5) == -1


@pytest.mark.parametrize(
    "v_back, inside, outside",
    [(0.5, 3 * math.pi / 4 + 0.01, 3 * math.pi / 4 - 0.01), (1.0, math.pi / 2 + 0.01, math.pi / 2 - 0.01)],
)
def test_reverse_only_inside_the_blind_cone(v_back: float, inside: float, outside: float) -> None:
    """theta_s = (1 + eta) pi / 2, eta = 1 - |v_BACK| / v_FOR: 135 deg for half speed back, 90 for full."""
    for sign in (1, -1):
        assert reverse_sign(sign * inside, 1.0, v_back) == -1
        assert reverse_sign(sign * outside, 1.0, v_back) == 1


def test_a_car_that_cannot_reverse_never_does() -> None:
    assert all(reverse_sign(a, 1.0, 0.0) == 1 for a in (0.0, 2.0, math.pi, -math.pi))


def test_hysteresis_keeps_the_way_the_car_is_going() -> None:
    h = math.radians(10)
    edge = 3 * math.pi / 4
    assert reverse_sign(edge + 0.5 * h, 1.0, 0.5, moving=+0.3, hysteresis=h) == 1  # going forward: keeps on
    assert reverse_sign(edge + 1.5 * h, 1.0, 0.5, moving=+0.3, hysteresis=h) == -1
    assert reverse_sign(edge - 0.5 * h, 1.0, 0.5, moving=-0.3, hysteresis=h) == -1  # backing: keeps on
    assert reverse_sign(edge - 1.5 * h, 1.0, 0.5, moving=-0.3, hysteresis=h) == 1


def test_converging_factor_is_continuous_and_capped() -> None:
    eps = 0.01
    assert converging_factor(0.5, eps) == pytest.approx(4.0)  # the third branch meets the second
    assert converging_factor(0.5000001, eps) == 4.0
    assert converging_factor(0.25, eps) == pytest.approx(1 / (0.25 * 0.75))
    assert converging_factor(-0.25, eps) == pytest.approx(1 / (0.25 * 0.75))
    assert converging_factor(0.0, eps) == 1 / eps
    assert converging_factor(1e-4, eps) == 1 / eps  # 1 / (p'(1 - p')) would exceed 1 / eps
    assert converging_factor(1.0, eps) == 4.0


def test_steering_feedback_holds_when_backing_up() -> None:
    """theta' = v tan(gamma) / L: backing at constant speed, the law's omega must drive theta' to
    the wanted rate, not run gamma into its stop (the printed omega = k_o (theta'* - theta') would)."""
    v, want = -0.4, 0.3  # a wanted turn rate the car can reach: |want| L / |v| < tan(gamma_max)
    gamma, dt = 0.0, 1.0 / 30.0
    for _ in range(300):
        theta_dot = v * math.tan(gamma) / MODEL.wheelbase
        omega = math.copysign(1.0, v) * PARAMS.k_o * (want - theta_dot)  # what heuristic() does
        gamma = MODEL.steer(gamma, MODEL.limit(v, omega)[1], dt)
    assert v * math.tan(gamma) / MODEL.wheelbase == pytest.approx(want, abs=1e-3)
    # heuristic() itself: backing (heading 0) onto a target behind and a little below, the motion
    # (direction theta + pi) must turn counter-clockwise, so theta' > 0, so gamma < 0 since v < 0.
    o = Odometry(0.0, 0.0, 0.0, vx=-0.4, vy=0.0, theta_dot=0.0, speed=-0.4)
    v_cmd, omega_cmd = heuristic(o, (-3.0, -0.5), PARAMS)
    assert v_cmd < 0 and omega_cmd < 0


def _grid(law: str, distance: float) -> list[bool]:
    out = []
    for i in range(8):
        for j in range(4):
            theta0, bearing = 2 * math.pi * i / 8, 2 * math.pi * j / 4 + 0.3
            target = (distance * math.cos(bearing), distance * math.sin(bearing))
            d = drive_to(MODEL, law, PARAMS, CarState(0.0, 0.0, theta0), target, time_limit=40.0)
            assert d.reached == (math.dist(tuple(d.path[-1, :2]), target) <= MODEL.wheelbase + 1e-9)
            out.append(d.reached)
    return out


def test_heuristic_law_reaches_every_target_of_a_grid() -> None:
    assert all(_grid("heuristic", 4.0))


def test_rough_law_drives_away_from_a_target_straight_behind() -> None:
    """theta'* of A.2 is the line-of-sight rate, 0 on the line: with v = k_v d > 0 the car drives
    straight on, the distance growing without end (the failure of Fig. 8.15)."""
    d = drive_to(MODEL, "rough", PARAMS, CarState(0.0, 0.0, 0.0), (-2.0, 0.0), time_limit=10.0)
    assert not d.reached
    dist = [math.dist(tuple(p[:2]), (-2.0, 0.0)) for p in d.path]
    assert all(b > a for a, b in itertools.pairwise(dist))
    v, _ = rough(Odometry(0.0, 0.0, 0.0), (-2.0, 0.0), PARAMS)
    assert v == pytest.approx(PARAMS.k_v * 2.0)  # and never backward


def test_heuristic_law_backs_onto_a_target_straight_behind() -> None:
    d = drive_to(MODEL, "heuristic", PARAMS, CarState(0.0, 0.0, 0.0), (-2.0, 0.0), time_limit=20.0)
    assert d.reached and d.reversed
    assert max(abs(p[1]) for p in d.path) < 0.05  # straight back along the line, no loop


@pytest.mark.parametrize("heading", [0.7, 2.0, -2.6])
def test_backing_and_going_forward_are_told_apart_whatever_the_heading(heading: float) -> None:
    """Catches a signed speed computed with the wrong sign or scale for headings off the x axis
    (the car's speed is its motion along its own heading, per second): the heuristic law backs
    straight onto a target 2 m behind the car and drives forward to one 2 m ahead, and the
    kinematic drive says which it did, for cars facing any way."""
    c, s = math.cos(heading), math.sin(heading)
    behind = drive_to(
        MODEL, "heuristic", PARAMS, CarState(1.0, 1.0, heading), (1.0 - 2 * c, 1.0 - 2 * s), time_limit=20.0
    )
    assert behind.reached and behind.reversed
    ahead = drive_to(
        MODEL, "heuristic", PARAMS, CarState(1.0, 1.0, heading), (1.0 + 2 * c, 1.0 + 2 * s), time_limit=20.0
    )
    assert ahead.reached and not ahead.reversed
    # a straight leg at full speed, then slowing: it gets there no sooner than at top speed
    assert ahead.time >= (2.0 - MODEL.wheelbase) / MODEL.max_speed - 1e-9


def test_a_car_at_rest_has_no_hysteresis_either_way() -> None:
    """Catches the hysteresis band applied to a car standing still (a speed of exactly 0 taken
    for going forward): at rest the critical angle is theta_s itself, 3 pi / 4 for a car that
    backs at half its forward speed (eta = 1/2)."""
    ts = 0.75 * math.pi
    band = math.radians(10.0)
    assert reverse_sign(ts + 0.5 * band, 1.0, 0.5, moving=0.0, hysteresis=band) == -1
    assert reverse_sign(ts - 0.5 * band, 1.0, 0.5, moving=0.0, hysteresis=band) == 1
    assert reverse_sign(ts + 0.5 * band, 1.0, 0.5, moving=0.3, hysteresis=band) == 1  # keeps going
    assert reverse_sign(ts - 0.5 * band, 1.0, 0.5, moving=-0.3, hysteresis=band) == -1  # keeps backing


def test_an_odometry_of_a_pose_alone_is_a_car_at_rest() -> None:
    """Catches a default rate that is not zero: Odometry(x, y, theta) describes a car standing
    still, so the line of sight to any target does not turn and neither law steers. Worked by
    hand for the rough law, target (0, 5) from the origin: v = k_v d = 5, theta'* = (x' dy - y' dx)
    / d^2 = 0 and omega = k_o (0 - 0) = 0."""
    o = Odometry(0.0, 0.0, 0.0)
    assert (o.vx, o.vy, o.theta_dot, o.speed) == (0.0, 0.0, 0.0, 0.0)
    assert rough(o, (0.0, 5.0), PARAMS) == pytest.approx((5.0, 0.0))
    _, omega = heuristic(o, (3.0, 4.0), PARAMS)
    assert omega == 0.0
