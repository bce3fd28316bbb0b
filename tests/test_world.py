"""Tests of swarmphys.world: touch events, sensor indices, parking, and walls stopping bodies."""

from __future__ import annotations

import math

import pymunk
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.bodies.disc import DiscRobot
from swarmphys.world import World, sensor_index

RADII = (0.025, 0.25, 2.5)
N_SENSORS = 8

# (heading, wall as a function of R, unit push direction, expected sensor)
WALL_CASES = [
    pytest.param(0.0, lambda R: ((10 * R, -5 * R), (10 * R, 5 * R)), (1.0, 0.0), 0, id="wall+x-heading0"),
    pytest.param(
        math.pi / 2, lambda R: ((10 * R, -5 * R), (10 * R, 5 * R)), (1.0, 0.0), 6, id="wall+x-heading90"
    ),
    pytest.param(0.0, lambda R: ((-5 * R, 10 * R), (5 * R, 10 * R)), (0.0, 1.0), 2, id="wall+y-heading0"),
]


def _push_into_wall(R: float, heading: float, wall, direction, step_fraction: float, steps: int = 200):
    """Drive one robot from the origin toward `wall`, re-commanding the velocity every step.

    Returns (touch events, smallest centre-to-wall-line distance seen, the world).
    """
    a, _ = wall
    w = World([wall], R, touch_sensors=N_SENSORS)
    disc = DiscRobot(R)
    w.add_robot(1, *disc.build((0.0, 0.0), heading))
    w.set_driven(1, True)
    speed = step_fraction * R / w.dt
    wall_coord = a[0] if direction[0] else a[1]
    events, closest = [], math.inf
    for _ in range(steps):
        w.set_velocity(1, direction[0] * speed, direction[1] * speed)
        w.step()
        events += w.drain_touches()
        x, y = w.position(1)
        closest = min(closest, wall_coord - (x if direction[0] else y))
    return events, closest, w


@pytest.mark.parametrize("R", RADII)
@pytest.mark.parametrize("heading, wall, direction, sensor", WALL_CASES)
def test_wall_touch_fires_once_on_the_facing_sensor(R, heading, wall, direction, sensor):
    # A quarter of R per step: slow enough that the contact persists for the whole push.
    events, closest, w = _push_into_wall(R, heading, wall(R), direction, 0.25)
    assert len(events) == 1, events
    ev = events[0]
    assert (ev.robot, ev.kind, ev.other, ev.sensor) == (1, "wall", 0, sensor)
    assert ev.time > 0.0
    # The body is held on its own side of the wall (this speed does not tunnel).
    assert closest > 0.25 * R
    assert w.angle(1) == pytest.approx(heading)  # contacts do not spin a wheeled robot


@pytest.mark.parametrize("R", RADII)
@pytest.mark.parametrize("heading, wall, direction, sensor", WALL_CASES)
def test_wall_stops_a_body_pushed_at_max_speed(R, heading, wall, direction, sensor):
    events, closest, _ = _push_into_wall(R, heading, wall(R), direction, DiscRobot(R).max_step)
    assert len(events) == 1
    assert events[0].sensor == sensor
    assert closest >= 0.9 * R


@pytest.mark.parametrize("R", RADII)
def test_wall_penetration_stays_within_slop_at_moderate_speed(R):
    _, closest, _ = _push_into_wall(R, 0.0, ((10 * R, -5 * R), (10 * R, 5 * R)), (1.0, 0.0), 0.25)
    assert closest >= 0.9 * R


@pytest.mark.parametrize("R", RADII)
def test_robot_touch_fires_one_event_per_robot_on_facing_sensors(R):
    w = World([], R, touch_sensors=N_SENSORS)
    disc = DiscRobot(R)
    # Headings chosen so that the facing sensors are not simply 0 and 4.
    w.add_robot(1, *disc.build((0.0, 0.0), 0.3))  # faces +x at -0.3 rad: sensor 0
    w.add_robot(7, *disc.build((10 * R, 0.0), 2.0))  # faces -x at pi - 2 = 1.14 rad: sensor 1
    parked_at = w.position(7)
    w.set_driven(1, True)
    events = []
    for _ in range(200):
        w.set_velocity(1, 0.25 * R / w.dt, 0.0)
        w.step()
        events += w.drain_touches()
    assert len(events) == 2, events
    by_robot = {e.robot: e for e in events}
    assert set(by_robot) == {1, 7}
    assert all(e.kind == "robot" for e in events)
    assert by_robot[1].other == 7 and by_robot[7].other == 1
    assert by_robot[1].sensor == sensor_index(0.0, 0.3, N_SENSORS) == 0
    assert by_robot[7].sensor == sensor_index(math.pi, 2.0, N_SENSORS) == 1
    assert by_robot[1].time == by_robot[7].time
    # The parked robot is STATIC: it is not moved by the push, and the driver stays in front of it.
    assert not w.is_driven(7)
    assert w.position(7) == parked_at
    assert w.position(1)[0] < parked_at[0]


def test_parking_makes_a_robot_static_and_driving_dynamic():
    R = 0.25
    w = World([], R)
    w.add_robot(3, *DiscRobot(R).build((1.0, 2.0), 0.5))
    body = w._bodies[3]
    assert body.body_type == pymunk.Body.STATIC  # robots are added parked
    assert not w.is_driven(3)
    w.set_driven(3, True)
    assert body.body_type == pymunk.Body.DYNAMIC and w.is_driven(3)
    assert body.mass > 0.0 and body.moment > 0.0
    w.set_velocity(3, 1.0, 0.0)
    w.step()
    assert w.position(3)[0] > 1.0
    w.set_driven(3, False)
    assert body.body_type == pymunk.Body.STATIC and not w.is_driven(3)
    assert tuple(body.velocity) == (0.0, 0.0)
    parked = w.position(3)
    for _ in range(10):
        w.step()
    assert w.position(3) == parked
    w.set_driven(3, True)  # toggling back works
    assert body.body_type == pymunk.Body.DYNAMIC and body.mass > 0.0


def test_robots_within_is_strict_and_excludes_far_robots():
    R = 0.1
    w = World([], R)
    for rid, x in [(1, 0.0), (2, 0.99), (3, 1.01), (4, 5.0)]:
        w.add_robot(rid, *DiscRobot(R).build((x, 0.0), 0.0))
    assert sorted(w.robots_within((0.0, 0.0), 1.0)) == [1, 2]
    assert sorted(w.robots_within((0.0, 0.0), 0.05)) == [1]  # distance smaller than R


@settings(max_examples=300, deadline=None)
@given(
    heading=st.floats(-10 * math.pi, 10 * math.pi, allow_nan=False),
    direction=st.floats(-10 * math.pi, 10 * math.pi, allow_nan=False),
    n=st.integers(1, 32),
)
def test_sensor_index_faces_the_direction(heading, direction, n):
    k = sensor_index(direction, heading, n)
    assert 0 <= k < n
    centre = k * 2.0 * math.pi / n + heading
    off = (direction - centre + math.pi) % (2.0 * math.pi) - math.pi
    assert abs(off) <= math.pi / n + 1e-9


def test_sensor_index_examples():
    assert sensor_index(0.0, 0.0, 8) == 0
    assert sensor_index(math.pi / 2, 0.0, 8) == 2
    assert sensor_index(0.0, math.pi / 2, 8) == 6
    assert sensor_index(math.pi, 0.0, 8) == 4
    assert sensor_index(-math.pi / 4, 0.0, 8) == 7


@pytest.mark.parametrize("R", RADII)
def test_parked_robot_holds_off_a_driver_pushed_at_max_speed(R):
    w = World([], R, touch_sensors=N_SENSORS)
    disc = DiscRobot(R)
    w.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    w.add_robot(2, *disc.build((10 * R, 0.0), 0.0))
    w.set_driven(1, True)
    closest = math.inf
    for _ in range(200):
        w.set_velocity(1, disc.max_speed(w.dt), 0.0)
        w.step()
        closest = min(closest, math.dist(w.position(1), w.position(2)))
    assert closest >= 1.9 * R
