"""A car following its route (control/car_follow.py): when the look ahead overrules the law, which
way the car goes and which way it steers. Every expected direction is worked out by hand from the
geometry (a target to the left, a wall ahead), not read from the module."""

from __future__ import annotations

import math

import pytest

from swarmphys.control.car_follow import CarFollower, car_model, law_params
from swarmphys.control.car_law import Odometry, control
from swarmphys.scenario.spec import DispatchParams

R = 0.1
DT = 1.0 / 30.0


def _follower(route, law: str = "heuristic") -> CarFollower:
    d = DispatchParams()
    model = car_model(R, d)
    return CarFollower(model, law, law_params(model, d), route, switch=3 * R, dt=DT)


def _wall_ahead(x_wall: float):
    """A look for a wall across the car's way at x = x_wall of its own frame: the gap at a point
    is how far in front of the wall it is (smaller going forward, larger backing off)."""

    def look(points) -> float:
        return min(x_wall - p[0] for p in points)

    return look


def _open(points) -> float:
    return 10.0


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_with_the_way_clear_the_car_drives_the_law(side: float) -> None:
    """Catches a guard that overrules a clear way (the K-turn taken in open space)."""
    f = _follower([(1.0, side * 0.5)])
    o = Odometry(0.0, 0.0, 0.0)
    assert f.command(o, 0.0, _open) == pytest.approx(control("heuristic", o, (1.0, side * 0.5), f.params))
    assert f.stroke == 0 and f.strokes == 0


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_wall_ahead_backs_the_car_off_steering_away_from_its_target(side: float) -> None:
    """Catches a K-turn stroke of the wrong sign: with a wall just ahead and the target ahead to
    the left (side +1), going forward closes the gap, so the car backs off; backing off with the
    wheels turned right (negative steering) swings its nose left, toward the target. Mirrored
    for a target to the right."""
    f = _follower([(1.0, side * 0.6)])
    o = Odometry(0.0, 0.0, 0.0)
    v, omega = f.command(o, 0.0, _wall_ahead(0.01))
    assert v < 0.0  # backward
    assert v == pytest.approx(-0.5 * f.model.max_reverse)  # at half the reverse speed
    assert math.copysign(1.0, omega) == -side  # steering turns away from the target's side
    assert f.stroke == -1 and f.strokes == 1


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_wall_behind_and_a_clear_front_strokes_forward_toward_the_target(side: float) -> None:
    """Catches the forward stroke turned the wrong way: the law is overruled by a touch (the car
    pressed against something), the way ahead is clear, so the stroke goes forward at half speed
    with the steering locked toward the target's side."""
    f = _follower([(0.3, side * 0.6)])
    o = Odometry(0.0, 0.0, 0.0)
    v, omega = f.command(o, 0.0, _open, pressed=True)
    assert v == pytest.approx(0.5 * f.model.max_speed)
    assert math.copysign(1.0, omega) == side
    assert f.stroke == 1 and f.strokes == 1


def test_boxed_in_the_car_stands_still_and_turns_its_wheels_toward_the_target() -> None:
    """Catches a boxed-in car that moves anyway: every stroke would close the gap."""
    f = _follower([(1.0, 0.6)])
    o = Odometry(0.0, 0.0, 0.0)

    def boxed(points) -> float:  # any motion at all brings the car nearer to something
        return 0.005 - max(abs(p[0]) + abs(p[1]) for p in points)

    v, omega = f.command(o, 0.0, boxed)
    assert v == 0.0 and omega > 0.0


def test_only_cars_with_the_right_of_way_in_the_way_the_car_waits() -> None:
    """Catches a car that manoeuvres round a car it should wait for, or waits for a wall."""
    f = _follower([(1.0, 0.0)])
    o = Odometry(0.0, 0.0, 0.0)
    v, _ = f.command(o, 0.0, _wall_ahead(0.01), look_past=_open)
    assert v == 0.0 and f.waits == 1 and f.stroke == 0
    v, _ = f.command(o, 0.0, _wall_ahead(0.01), look_past=_wall_ahead(0.01))
    assert v < 0.0 and f.waits == 1  # a wall: it backs off instead


def test_a_waypoint_is_taken_within_switch_and_the_last_is_arrived_at_below_L() -> None:
    """Catches the next leg taken too early or never, and arrival judged off the last leg or
    while still moving."""
    f = _follower([(1.0, 0.0), (2.0, 0.0)])
    f.command(Odometry(0.5, 0.0, 0.0), 0.0, _open)
    assert f.leg == 0  # 0.5 from the waypoint, switch 0.3
    f.command(Odometry(0.75, 0.0, 0.0), 0.0, _open)
    assert f.leg == 1 and f.last_leg
    L = f.model.wheelbase
    assert f.arrived(Odometry(2.0 - 0.9 * L, 0.0, 0.0))
    assert not f.arrived(Odometry(2.0 - 1.1 * L, 0.0, 0.0))
    assert not f.arrived(Odometry(2.0 - 0.9 * L, 0.0, 0.0, speed=0.5 * f.model.max_speed))
    g = _follower([(1.0, 0.0), (2.0, 0.0)])
    assert not g.arrived(Odometry(1.0, 0.0, 0.0))  # on the first leg, not arrived


def test_circling_a_target_inside_its_turning_circle_it_backs_off() -> None:
    """Catches the limit-cycle escape never firing, or firing at once: a target beside the car,
    nearer than its turning radius, is orbited for ever by the law alone; after a lap and a half
    (3 pi r_min / v_max seconds) near it, the car backs off in a stroke."""
    f = _follower([(0.0, 0.5 * R)])
    m = f.model
    lap_and_a_half = 3.0 * math.pi * m.min_turn_radius / m.max_speed
    o = Odometry(0.0, 0.0, 0.0)
    steps = 0
    while f.stroke == 0 and steps < 10_000:
        f.command(o, 0.0, _open)
        steps += 1
    assert f.stroke == -1
    assert steps * DT == pytest.approx(lap_and_a_half, abs=2 * DT)


def test_a_car_that_cannot_reverse_never_strokes_backward() -> None:
    """Catches a backward stroke of speed zero offered to a car with no reverse gear (it would
    'stroke' standing still for ever): boxed in by a wall ahead, it stands and steers."""
    from dataclasses import replace

    d = DispatchParams()
    model = replace(car_model(R, d), max_reverse=0.0)
    f = CarFollower(model, "heuristic", law_params(model, d), [(1.0, 0.6)], switch=3 * R, dt=DT)
    for _ in range(5):
        v, omega = f.command(Odometry(0.0, 0.0, 0.0), 0.0, _wall_ahead(0.01))
        assert v == 0.0 and omega > 0.0
    assert f.stroke != -1


def test_a_rerouted_car_drops_its_k_turn_and_drives_the_law() -> None:
    """Catches a reroute that leaves the car in a K-turn stroke: backed off a wall ahead
    (stroke -1), then given a new route with the way clear, the car drives the law at once,
    even though its waypoint is 31 degrees off its heading (more than the 25 degrees at which a
    stroke ends by itself)."""
    target = (1.0, 0.6)  # atan(0.6) = 31 degrees to the left
    f = _follower([target])
    o = Odometry(0.0, 0.0, 0.0)
    f.command(o, 0.0, _wall_ahead(0.01))
    assert f.stroke == -1  # backing off the wall
    f.reroute([target])
    assert (f.leg, f.stroke) == (0, 0)
    assert f.command(o, 0.0, _open) == pytest.approx(control("heuristic", o, target, f.params))
    assert f.stroke == 0 and f.strokes == 1  # no new stroke begun


def test_arrival_needs_the_car_below_a_twentieth_of_its_top_speed() -> None:
    """Catches a loosened stop test: a car on its last leg within L of the target has arrived
    only when its speed is below 5 % of v_FOR; at exactly 5 % it is still moving (the rough law,
    which never slows to a stop, arrives at any speed)."""
    f = _follower([(2.0, 0.0)])
    L, v_for = f.model.wheelbase, f.model.max_speed
    here = (2.0 - 0.5 * L, 0.0)
    assert f.arrived(Odometry(*here, 0.0, speed=0.049 * v_for))
    assert not f.arrived(Odometry(*here, 0.0, speed=0.05 * v_for))
    assert not f.arrived(Odometry(*here, 0.0, speed=-0.05 * v_for))  # backing in at 5 %: moving too
    rough = _follower([(2.0, 0.0)], law="rough")
    assert rough.arrived(Odometry(*here, 0.0, speed=0.5 * v_for))
