"""The front-wheeled car (eq. 7.3): kinematics against closed forms, limits, the body in the world."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.bodies.car import Car, CarState, FrontWheeledCar
from swarmphys.bodies.disc import DiscRobot
from swarmphys.world.physics import World

R = 0.25
MODEL = FrontWheeledCar.for_robot(R)


def _centre(s: CarState, model: FrontWheeledCar) -> tuple[float, float, float]:
    """Centre and radius of the circle a car with fixed steering drives (turning left: centre to the left)."""
    rho = model.wheelbase / math.tan(s.gamma)
    return s.x - rho * math.sin(s.theta), s.y + rho * math.cos(s.theta), abs(rho)


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(
    gamma=st.floats(0.05, 0.69).flatmap(lambda g: st.sampled_from([g, -g])),
    v=st.floats(-0.5, 1.0).filter(lambda v: abs(v) > 0.01),
    theta=st.floats(-math.pi, math.pi),
)
def test_constant_inputs_trace_a_circle_of_radius_L_over_tan_gamma(
    gamma: float, v: float, theta: float
) -> None:
    s = CarState(1.0, -2.0, theta, gamma)
    cx, cy, rho = _centre(s, MODEL)
    assert rho == pytest.approx(MODEL.wheelbase / math.tan(abs(gamma)))
    dt = 1.0 / 30.0
    for k in range(1, 200):
        s = MODEL.step(s, v, 0.0, dt)
        assert math.hypot(s.x - cx, s.y - cy) == pytest.approx(rho, abs=1e-9)
        # heading advances at v tan(gamma) / L (eq. 7.3), exactly
        assert s.theta == pytest.approx(theta + k * dt * v * math.tan(gamma) / MODEL.wheelbase, abs=1e-9)


def test_straight_ahead_with_zero_steering() -> None:
    s = CarState(0.0, 0.0, math.pi / 3, 0.0)
    for _ in range(30):
        s = MODEL.step(s, 0.6, 0.0, 0.1)
    assert (s.x, s.y) == pytest.approx((1.8 * math.cos(math.pi / 3), 1.8 * math.sin(math.pi / 3)))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-50, 50)), min_size=1, max_size=60))
def test_limits_hold_for_any_inputs(inputs: list[tuple[float, float]]) -> None:
    s, dt = CarState(0.0, 0.0, 0.0), 1.0 / 30.0
    for v, omega in inputs:
        nxt = MODEL.step(s, v, omega, dt)
        assert abs(nxt.gamma) <= MODEL.max_steer + 1e-12
        assert abs(nxt.gamma - s.gamma) <= MODEL.max_steer_rate * dt + 1e-12
        travelled = math.hypot(nxt.x - s.x, nxt.y - s.y)
        assert travelled <= max(MODEL.max_speed, MODEL.max_reverse) * dt + 1e-12
        s = nxt


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_steering_held_hard_over_stops_at_forty_degrees_four_degrees_a_step(sign: float) -> None:
    """Catches a steering limit or a steering-rate limit that moved or is not applied: random
    inputs above never hold the wheel long enough to reach the limit. Table 7.1's car (40
    degrees, 120 degrees per second) at 30 steps a second turns its wheels 4 degrees a step and
    stops at 40 degrees, after ten steps; the circle it then drives has radius 1.5 R / tan 40."""
    s, dt = CarState(0.0, 0.0, 0.0), 1.0 / 30.0
    for k in range(1, 16):
        s = MODEL.step(s, 0.2, sign * 100.0, dt)
        assert s.gamma == pytest.approx(sign * math.radians(min(4.0 * k, 40.0)), abs=1e-12)
    assert MODEL.min_turn_radius == pytest.approx(1.5 * R / math.tan(math.radians(40.0)))
    rho = _centre(s, MODEL)[2]
    assert rho == pytest.approx(0.4469, abs=1e-4)


def test_speed_is_held_within_four_radii_a_second_forward_and_two_back() -> None:
    """Catches speed limits that moved or swapped (the defaults: 4 R/s forward, half of it back)."""
    for v, expected in [(10.0, 4 * R), (-10.0, -2 * R), (0.3, 0.3), (-0.3, -0.3)]:
        s = MODEL.step(CarState(0.0, 0.0, 0.0), v, 0.0, 1.0)
        assert s.x == pytest.approx(expected) and s.y == pytest.approx(0.0)


def test_reverse_limit_is_the_backward_speed() -> None:
    s = MODEL.step(CarState(0.0, 0.0, 0.0), -10.0, 0.0, 1.0)
    assert s.x == pytest.approx(-MODEL.max_reverse) and MODEL.max_reverse == pytest.approx(
        0.5 * MODEL.max_speed
    )


def _world_car(walls, start, heading):
    w = World(walls, R)
    w.add_robot(1, *DiscRobot(R).build(start, heading))
    w.set_driven(1, True)
    return w, Car(w, 1, MODEL)


def test_body_follows_the_kinematics_in_free_space() -> None:
    w, car = _world_car([((-50, -50), (-49, -50))], (0.0, 0.0), 0.3)
    car.gamma = 0.4
    cx, cy, rho = _centre(car.state(), MODEL)
    for _ in range(150):
        car.command(MODEL.max_speed, 0.0)
        w.step()
        car.settle()
        x, y = w.position(1)
        assert math.hypot(x - cx, y - cy) == pytest.approx(rho, abs=1e-6)
    half_turn = 0.5 * MODEL.max_speed * math.tan(0.4) / MODEL.wheelbase * w.dt
    assert car.speed == pytest.approx(MODEL.max_speed * math.sin(half_turn) / half_turn)  # the chord per step


def test_car_driven_at_a_wall_fires_its_touch_sensor_and_stops() -> None:
    wall = ((2.0, -3.0), (2.0, 3.0))
    w, car = _world_car([wall], (0.0, 0.0), 0.0)
    touches, pressed = [], []
    for _ in range(200):
        car.command(MODEL.max_speed, 0.0)
        if w.pressed(1) is not None:
            pressed.append(w.pressed(1))
        w.step()
        car.settle()
        touches += w.drain_touches()
        assert w.position(1)[0] <= 2.0 - 0.9 * R  # never through the wall, never into it
    front = [t for t in touches + pressed if t.kind == "wall"]
    assert front and all(t.sensor == 0 for t in front)  # the sensor facing the heading
    assert w.position(1)[0] == pytest.approx(2.0 - R, abs=0.03 * R)
    assert abs(car.speed) < 1e-9  # stopped: it drives no further and (7.3) turns no further


def test_a_car_told_to_stand_still_reports_no_speed_while_it_steers() -> None:
    """Catches a standing car that reports a speed: after driving, a step at v = 0 (wheels
    turning) drives no chord, so the realised speed is 0 and the body neither moves nor turns."""
    w, car = _world_car([((-50, -50), (-49, -50))], (0.0, 0.0), 0.3)
    for _ in range(5):
        car.command(MODEL.max_speed, 0.0)
        w.step()
        car.settle()
    assert car.speed == pytest.approx(MODEL.max_speed)  # it was moving
    before, heading = w.position(1), w.angle(1)
    car.command(0.0, MODEL.max_steer_rate)
    w.step()
    car.settle()
    assert car.speed == 0.0
    assert w.position(1) == pytest.approx(before, abs=1e-12) and w.angle(1) == pytest.approx(heading)
