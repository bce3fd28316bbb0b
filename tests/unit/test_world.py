"""Tests of swarmphys.world.physics: touch events, sensor indices, parking, and walls stopping bodies."""

from __future__ import annotations

import math

import pymunk
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.bodies.disc import DiscRobot
from swarmphys.world.physics import World, sensor_index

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
    body = w.body(3)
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


# -- touch events when sliding, at a corner, at rest; the pressed sensor ------------------------

# (heading, sensor facing east, sensor facing south) for N_s = 8, sensor 0 on the heading and
# indices counter-clockwise, sensor k centred at heading + k * 45 deg (counted by hand):
# heading 0: east is 0 deg -> 0, south is -90 deg -> 6; heading 90 deg: east is -90 deg
# relative -> 6, south -180 deg -> 4; heading 135 deg: east -135 deg -> 5, south -225 deg -> 3.
HAND_SENSORS = [(0.0, 0, 6), (math.pi / 2, 6, 4), (3 * math.pi / 4, 5, 3)]


def _corner_world(R: float, heading: float):
    """An east wall (index 0) at x = 10 R and a south wall (index 1) at y = -20 R; one robot
    at the origin, driven."""
    walls = [((10 * R, -20 * R), (10 * R, 40 * R)), ((-40 * R, -20 * R), (10 * R, -20 * R))]
    w = World(walls, R, touch_sensors=N_SENSORS)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), heading))
    w.set_driven(1, True)
    return w


def _drive(w: World, vx: float, vy: float, steps: int) -> list:
    events = []
    for _ in range(steps):
        w.set_velocity(1, vx, vy)
        w.step()
        events += w.drain_touches()
    return events


@pytest.mark.parametrize("R", RADII)
@pytest.mark.parametrize("heading, east, south", HAND_SENSORS)
def test_touch_events_approach_rest_slide_and_corner(R, heading, east, south):
    """One event per new contact (pymunk's begin): none while resting against the wall or
    sliding along it, a second one when the slide reaches the corner's other wall."""
    w = _corner_world(R, heading)
    v = 0.5 * R / w.dt  # half a radius per step
    events = _drive(w, v, 0.0, 40)  # 9 R to go: it arrives after about 18 steps
    assert [(e.robot, e.kind, e.other, e.sensor) for e in events] == [(1, "wall", 0, east)]
    x_touch = w.position(1)[0]
    assert 10 * R - x_touch == pytest.approx(0.98 * R, abs=0.011 * R)  # stopped where it touched
    assert _drive(w, 0.0, 0.0, 20) == []  # at rest against the wall, driven
    assert _drive(w, v, v, 20) == []  # pushing into the wall while sliding north along it
    assert w.position(1) == pytest.approx((x_touch, 10 * R), abs=1e-9 * R)  # 20 * 0.5 R north, x kept
    assert _drive(w, -v, 0.0, 2) == []  # moving 1 R off the wall begins nothing ...
    events = _drive(w, v, 0.0, 4)  # ... coming back to it is a new contact: one event
    assert [(e.kind, e.other, e.sensor) for e in events] == [("wall", 0, east)]
    events = _drive(w, v, -v, 80)  # slide south along the east wall into the corner (29 R away)
    assert [(e.kind, e.other, e.sensor) for e in events] == [("wall", 1, south)]
    x, y = w.position(1)
    assert x == pytest.approx(x_touch, abs=1e-9 * R)
    assert y + 20 * R == pytest.approx(0.98 * R, abs=0.011 * R)
    assert _drive(w, v, -v, 20) == []  # wedged in the corner: no new contact ...
    assert w.position(1) == pytest.approx((x, y), abs=1e-9 * R)  # ... and no motion
    w.set_driven(1, False)  # parked (STATIC) against both walls
    for _ in range(20):
        w.step()
    assert w.drain_touches() == []
    assert sorted((t.other, t.sensor) for t in w.touching_walls(1)) == [(0, east), (1, south)]


@pytest.mark.parametrize("R", RADII)
@pytest.mark.parametrize("heading, east, south", HAND_SENSORS)
def test_pressed_sensor_faces_the_wall_pushed_on(R, heading, east, south):
    """A robot touching a wall and pushing on it reports the sensor facing that wall as pressed
    (the contact began earlier, so no touch event fires): when the wall cuts the command at once,
    and when the swept query cuts a command that would carry it into the wall."""
    w = _corner_world(R, heading)
    v = 0.5 * R / w.dt
    events = _drive(w, v, 0.0, 40)  # now touching the east wall
    assert len(events) == 1
    w.set_velocity(1, v, 0.0)  # straight into it: cut to nothing
    assert w.velocity(1) == pytest.approx((0.0, 0.0), abs=1e-12)
    p = w.pressed(1)
    assert p is not None and (p.robot, p.kind, p.other, p.sensor) == (1, "wall", 0, east)
    w.set_velocity(1, v, v)  # into it and along it: slides north, the east sensor pressed
    assert w.velocity(1) == pytest.approx((0.0, v))
    assert (w.pressed(1).other, w.pressed(1).sensor) == (0, east)
    w.set_velocity(1, -v, 0.0)  # away from it: nothing pressed
    assert w.pressed(1) is None and w.velocity(1) == pytest.approx((-v, 0.0))
    # 1.5 R above the south wall: a step of 2 R south would enter it; the swept query cuts it
    w2 = _corner_world(R, heading)
    w2.set_driven(1, False)
    w2.remove_robot(1)
    w2.add_robot(1, *DiscRobot(R).build((0.0, -18.5 * R), heading))
    w2.set_driven(1, True)
    w2.set_velocity(1, 0.0, -2 * R / w2.dt)
    p = w2.pressed(1)
    assert p is not None and (p.kind, p.other, p.sensor) == ("wall", 1, south)
    assert w2.velocity(1)[1] * w2.dt == pytest.approx(-(1.5 - 0.98) * R, rel=1e-6)


def test_pressed_against_a_parked_robot_names_it():
    """Pushing on a robot it already touches: the pressed sensor faces that robot."""
    R = 0.25
    w = World([], R, touch_sensors=N_SENSORS)
    w.add_robot(1, *DiscRobot(R).build((0.0, 0.0), math.pi / 2))
    w.add_robot(5, *DiscRobot(R).build((0.0, -1.96 * R), 0.0))  # just south of it, in contact
    w.set_driven(1, True)
    w.set_velocity(1, 0.0, -1.0)
    p = w.pressed(1)
    assert (p.kind, p.other, p.sensor) == ("robot", 5, 4)  # south is 180 deg from heading 90 deg
    assert w.velocity(1) == pytest.approx((0.0, 0.0), abs=1e-12)


@pytest.mark.parametrize(
    ("radius", "min_travel", "fast", "speed"),
    [
        (0.1, 0.0, False, 0.08 * 30),  # 0.8 R a step at 30 steps a second
        (0.1, 0.05, False, 0.08 * 30),  # a floor of 0.05 m a step is below 0.8 R: no effect
        (0.01, 0.05, True, 0.05 * 30),  # a tiny robot keeps 0.05 m a step: faster than 0.8 R
    ],
)
def test_a_robot_s_top_speed_is_0_8_radii_a_step_or_its_travel_floor(radius, min_travel, fast, speed):
    """Catches the per-step travel limit or its floor computed wrongly, and `fast` (a step may
    carry the body farther than 0.8 R, so movers must be kept from crossing) turned: worked out
    by hand for a step of 1/30 s."""
    disc = DiscRobot(radius, min_travel=min_travel)
    assert disc.fast is fast
    assert disc.max_speed(1.0 / 30.0) == pytest.approx(speed)
