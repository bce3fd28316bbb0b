"""Making room (phases/dispatch_room.py): an arrived car drives straight out along its own axis,
holds while the boxed-in car still needs the room, and comes back to where it stood."""

from __future__ import annotations

import math

import pytest

from swarmphys.algorithms.localisation import Pose
from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.phases.dispatch_room import HOLD_S, MakeRoom, away_sign

R = 0.105
DT = 1.0 / 30.0
MODEL = FrontWheeledCar.for_robot(R)


def _drive(room: MakeRoom, s: CarState, steps: int, gone=lambda k: False, clear=lambda sign: True):  # type: ignore[no-untyped-def]
    """Run the stroke on the car model (no world): the states, and the step it came home."""
    states = [s]
    for k in range(steps):
        v, omega, home = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, gone(k))
        if home:
            return states, k
        s = MODEL.step(s, v, omega, DT)
        states.append(s)
    return states, None


@pytest.mark.parametrize("theta", [0.0, 1.0, -2.5])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_out_along_the_axis_then_back_to_the_same_pose(theta: float, sign: float) -> None:
    """Catches a stroke that curves (wheels not straightened first) or comes back short or past
    where it stood: out `reach` along its axis, then home within a step's travel, same heading."""
    start = CarState(1.0, 2.0, theta, gamma=0.6)  # arrived with its wheels turned
    room = MakeRoom(for_car=7, sign=sign, home=Pose(1.0, 2.0, theta), reach=3 * R)
    states, home = _drive(room, start, 2000, gone=lambda k: k > 120)
    assert home is not None
    far = max(states, key=lambda s: math.dist((s.x, s.y), (1.0, 2.0)))
    assert math.dist((far.x, far.y), (1.0, 2.0)) == pytest.approx(3 * R, abs=0.5 * MODEL.max_speed * DT)
    ahead = (far.x - 1.0) * math.cos(theta) + (far.y - 2.0) * math.sin(theta)
    assert math.copysign(1.0, ahead) == sign  # forward for +1, backward for -1
    end = states[-1]
    assert math.dist((end.x, end.y), (1.0, 2.0)) < 1e-6
    assert end.theta == pytest.approx(theta, abs=1e-9)


def test_it_holds_while_the_other_car_needs_the_room_and_at_most_hold_s() -> None:
    """Catches a car that comes back while the boxed-in car is still in its way, or that waits
    for ever for one that never leaves."""
    room = MakeRoom(for_car=7, sign=1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)
    _, home = _drive(room, CarState(0.0, 0.0, 0.0), 3000)  # the other car never goes
    assert home is not None
    out_steps = math.ceil(3 * R / (0.5 * MODEL.max_speed * DT))
    assert home * DT > HOLD_S + 2 * out_steps * DT * 0.9


def test_a_blocked_way_ends_the_stroke_out_and_delays_the_way_back() -> None:
    """Catches a stroke that drives into what its look sees: out until the way is blocked, and
    back only once it is clear again."""
    room = MakeRoom(for_car=7, sign=-1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)
    blocked_back = {"on": False}

    def clear(sign: float) -> bool:
        return not (sign < 0 and blocked_back["on"]) and not (sign > 0 and blocked_back["on"])

    s = CarState(0.0, 0.0, 0.0)
    for _ in range(10):  # a little way out
        v, omega, _ = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, False)
        s = MODEL.step(s, v, omega, DT)
    blocked_back["on"] = True
    out = s.x
    for _ in range(50):  # blocked: it stops, and the other car has gone, but the way back is taken
        v, omega, home = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, True)
        assert v == 0.0 and not home
        s = MODEL.step(s, v, omega, DT)
    assert s.x == out < 0.0
    blocked_back["on"] = False
    states, home = _drive(room, s, 500, gone=lambda k: True, clear=clear)
    assert home is not None and abs(states[-1].x) < 1e-6


def test_away_is_the_way_along_the_axis_that_leaves_the_other_car() -> None:
    assert away_sign(Pose(0.0, 0.0, 0.0), (-0.2, 0.1)) == 1.0
    assert away_sign(Pose(0.0, 0.0, 0.0), (0.2, 0.1)) == -1.0
    assert away_sign(Pose(0.0, 0.0, math.pi / 2), (0.05, 0.2)) == -1.0
