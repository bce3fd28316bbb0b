"""Making room (phases/dispatch_room.py): an arrived car drives straight out along its own axis,
holds while the stuck car still needs the room, and comes back to where it stood."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from swarmphys.algorithms.localisation import Pose
from swarmphys.bodies.car import CarState, FrontWheeledCar
from swarmphys.phases.dispatch_room import HOLD_S, MakeRoom, away_sign

R = 0.105
DT = 1.0 / 30.0
MODEL = FrontWheeledCar.for_robot(R)


def _drive(
    room: MakeRoom,
    s: CarState,
    steps: int,
    gone: Callable[[int], bool] = lambda k: False,
    clear: Callable[[float], bool] = lambda sign: True,
) -> tuple[list[CarState], int | None]:
    """Run the stroke on the car model (no world): the states, and the step it was over."""
    states = [s]
    for k in range(steps):
        v, omega = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, gone(k))
        if room.phase in ("home", "blocked"):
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
    states, over = _drive(room, start, 2000, gone=lambda k: k > 120)
    assert over is not None and room.phase == "home"
    far = max(states, key=lambda s: math.dist((s.x, s.y), (1.0, 2.0)))
    assert math.dist((far.x, far.y), (1.0, 2.0)) == pytest.approx(3 * R, abs=0.5 * MODEL.max_speed * DT)
    ahead = (far.x - 1.0) * math.cos(theta) + (far.y - 2.0) * math.sin(theta)
    assert math.copysign(1.0, ahead) == sign  # forward for +1, backward for -1
    end = states[-1]
    assert math.dist((end.x, end.y), (1.0, 2.0)) < 1e-6
    assert end.theta == pytest.approx(theta, abs=1e-9)


def test_it_holds_while_the_other_car_needs_the_room_and_at_most_hold_s() -> None:
    """Catches a car that comes back while the stuck car is still in its way, or that waits for
    ever for one that never leaves."""
    room = MakeRoom(for_car=7, sign=1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)
    _, over = _drive(room, CarState(0.0, 0.0, 0.0), 3000)  # the other car never goes
    assert over is not None and room.phase == "home"
    out_steps = math.ceil(3 * R / (0.5 * MODEL.max_speed * DT))
    assert over * DT > HOLD_S + 2 * out_steps * DT * 0.9


def test_once_the_other_car_has_gone_it_stops_going_out_and_comes_back() -> None:
    """Catches a stroke that drives its whole reach out after the stuck car no longer needs it."""
    room = MakeRoom(for_car=7, sign=-1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)
    states, over = _drive(room, CarState(0.0, 0.0, 0.0), 500, gone=lambda k: k >= 5)
    assert over is not None and room.phase == "home"
    assert min(s.x for s in states) > -6 * 0.5 * MODEL.max_reverse * DT  # out for 5 steps at most
    assert abs(states[-1].x) < 1e-6


def test_a_blocked_way_ends_the_stroke_out_and_delays_the_way_back() -> None:
    """Catches a stroke that drives into what its look sees: out until the way is blocked, and
    back only once it is clear again."""
    room = MakeRoom(for_car=7, sign=-1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)
    blocked = {"on": False}

    def clear(sign: float) -> bool:
        return not blocked["on"]  # something stands round it, either way

    s = CarState(0.0, 0.0, 0.0)
    for _ in range(10):  # a little way out
        v, omega = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, False)
        s = MODEL.step(s, v, omega, DT)
    blocked["on"] = True
    out = s.x
    for _ in range(50):  # blocked: it stops, and the other car has gone, but the way back is taken
        v, omega = room.command(Pose(s.x, s.y, s.theta), s.gamma, MODEL, DT, clear, True)
        assert v == 0.0 and room.phase == "back"
        s = MODEL.step(s, v, omega, DT)
    assert s.x == out < 0.0
    blocked["on"] = False
    states, over = _drive(room, s, 500, gone=lambda k: True, clear=clear)
    assert over is not None and room.phase == "home" and abs(states[-1].x) < 1e-6


def test_a_way_back_taken_for_hold_s_ends_it_blocked() -> None:
    """Catches a car that waits for its way back until the drive's time limit (and is then
    reported as an arrived car that ran out of time)."""
    room = MakeRoom(for_car=7, sign=1.0, home=Pose(0.0, 0.0, 0.0), reach=3 * R)

    def clear(sign: float) -> bool:
        return sign > 0  # out is clear, back never is

    _, over = _drive(room, CarState(0.0, 0.0, 0.0), 5000, gone=lambda k: k > 30, clear=clear)
    assert over is not None and room.phase == "blocked"
    assert over * DT == pytest.approx(HOLD_S + 31 * DT, abs=2 * DT + 3 * R / (0.5 * MODEL.max_speed))


def test_away_is_the_way_along_the_axis_that_leaves_the_other_car() -> None:
    assert away_sign(Pose(0.0, 0.0, 0.0), (-0.2, 0.1)) == 1.0
    assert away_sign(Pose(0.0, 0.0, 0.0), (0.2, 0.1)) == -1.0
    assert away_sign(Pose(0.0, 0.0, math.pi / 2), (0.05, 0.2)) == -1.0
