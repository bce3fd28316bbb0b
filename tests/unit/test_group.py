"""Several robots driven at once (control/group.py): in the fast regime, where a step is longer
than a body, movers must not pass through each other, nor stop for one they would miss; in
free flight (nothing within reach) a mover is not looked at every step, and that changes
nothing but the work: the same steps, the same places, the same touch events."""

from __future__ import annotations

import math

import pytest

from swarmphys.bodies.disc import DiscRobot
from swarmphys.control import group
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

R = 0.1
FAST = DiscRobot(R, min_travel=1.0)  # 1 m a step: ten radii, far beyond 0.8 R


def _two(a: tuple[float, float], b: tuple[float, float]) -> tuple[World, Controller]:
    w = World([((-9.0, -9.0), (9.0, -9.0))], R)
    w.add_robot(1, *FAST.build(a, 0.0))
    w.add_robot(2, *FAST.build(b, 0.0))
    return w, Controller(w, FAST, 5.0)


def test_fast_movers_driven_at_each_other_stop_touching() -> None:
    """Catches a contact distance other than 2R (scaled wrongly, or squared wrongly): two fast
    movers 3 m apart swap places head-on. Step 1 takes each 1 m (1 m apart after it); in step 2
    they close at 2 m a step and touch (0.2 m apart) at 0.4 of it: they stop at x = 1.4 and
    1.6, neither passing the other nor stopping short, and neither arrives."""
    assert FAST.fast
    w, ctl = _two((0.0, 0.0), (3.0, 0.0))
    assert ctl.move_all({1: (3.0, 0.0), 2: (0.0, 0.0)}) == {1: False, 2: False}
    assert w.position(1) == pytest.approx((1.4, 0.0), abs=1e-9)
    assert w.position(2) == pytest.approx((1.6, 0.0), abs=1e-9)
    assert math.dist(w.position(1), w.position(2)) == pytest.approx(2 * R)


def test_fast_movers_on_lanes_five_radii_apart_pass_each_other() -> None:
    """Catches movers cut short for a meeting that never comes: on parallel lanes 0.5 m apart
    (5 R, more than the 2R of contact) the two swap ends of their lanes unhindered."""
    w, ctl = _two((0.0, 0.0), (3.0, 0.5))
    assert ctl.move_all({1: (3.0, 0.0), 2: (0.0, 0.5)}) == {1: True, 2: True}
    assert w.position(1) == pytest.approx((3.0, 0.0), abs=0.02 * R)
    assert w.position(2) == pytest.approx((0.0, 0.5), abs=0.02 * R)


SLOW = DiscRobot(R)  # 0.8 R a step: the regime of every bundled floor


def _room(robots: dict[int, tuple[float, float]]) -> tuple[World, Controller]:
    """A 10 x 10 m room with the given robots (parked)."""
    corners = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
    w = World(list(zip(corners, corners[1:] + corners[:1], strict=True)), R)
    w.touch_log = []
    for rid, p in robots.items():
        w.add_robot(rid, *SLOW.build(p, 0.0))
    return w, Controller(w, SLOW, 5.0)


def _drive(robots, targets, monkeypatch, free_flight: bool):
    """Run one move_all, counting the swept queries; with free_flight off every mover is looked
    at (and its velocity swept) every step, as a per-step controller does."""
    if not free_flight:
        monkeypatch.setattr(group, "free_steps", lambda *a: 0)
    w, ctl = _room(robots)
    swept = 0
    inner = w._swept

    def counting(*a):
        nonlocal swept
        swept += 1
        return inner(*a)

    monkeypatch.setattr(w, "_swept", counting)
    arrived = ctl.move_all(targets)
    return w, arrived, swept


# three movers: one across the open room, one into the wall at x = 10, one into a parked robot
ROBOTS = {1: (1.0, 1.0), 2: (5.0, 5.0), 3: (2.0, 8.0), 4: (6.0, 8.0)}
TARGETS = {1: (8.0, 3.0), 2: (10.5, 5.0), 3: (6.5, 8.0)}


def test_free_flight_changes_neither_the_steps_nor_the_places_nor_the_touches(monkeypatch) -> None:
    """Catches a free flight that overshoots its goal, flies into a wall or a body, or ends a
    step early or late: the run with free flight and the one that looks at every mover every
    step take the same physics steps to the same places (to 1e-9 m), with the same touch events
    (the wall for mover 2, robot 4 for mover 3), and arrive or stall alike."""
    ref, ref_arrived, ref_swept = _drive(ROBOTS, TARGETS, monkeypatch, free_flight=False)
    monkeypatch.undo()
    w, arrived, swept = _drive(ROBOTS, TARGETS, monkeypatch, free_flight=True)
    assert arrived == ref_arrived == {1: True, 2: False, 3: False}
    assert w.steps == ref.steps
    for rid in ROBOTS:
        assert w.position(rid) == pytest.approx(ref.position(rid), abs=1e-9)
    key = [(t.robot, t.kind, t.other) for t in w.touch_log]
    assert key == [(t.robot, t.kind, t.other) for t in ref.touch_log]
    assert (2, "wall", 1) in key and (3, "robot", 4) in key
    assert w.position(2)[0] == pytest.approx(10.0 - R, abs=0.03 * R)  # stopped at the wall
    assert math.dist(w.position(3), w.position(4)) == pytest.approx(2 * R, abs=0.03 * R)
    # the open parts needed none: what is left is mostly the two stalls pressing on (30 steps each)
    assert swept < ref_swept / 3


def test_a_free_flight_ends_before_a_mover_coming_head_on_can_reach_it(monkeypatch) -> None:
    """Catches a free flight that counts only its own motion toward what is near: two movers 4 m
    apart driven through each other's places meet half way and stop touching (2R apart), as
    when each is looked at every step."""
    robots, targets = {1: (3.0, 5.0), 2: (7.0, 5.0)}, {1: (8.0, 5.0), 2: (2.0, 5.0)}
    ref, ref_arrived, _ = _drive(robots, targets, monkeypatch, free_flight=False)
    monkeypatch.undo()
    w, arrived, _ = _drive(robots, targets, monkeypatch, free_flight=True)
    assert arrived == ref_arrived == {1: False, 2: False}
    assert math.dist(w.position(1), w.position(2)) == pytest.approx(2 * R, abs=0.03 * R)
    for rid in robots:
        assert w.position(rid) == pytest.approx(ref.position(rid), abs=1e-9)


def test_free_steps_is_zero_with_a_body_within_one_step() -> None:
    """Catches a free flight granted into contact: a mover whose gap to a parked robot is less
    than one step's closing gets 0 (its velocity is swept), one far from everything gets as
    many steps as its goal is away, at most the cap."""
    w, ctl = _room({1: (5.0, 5.0), 2: (5.0 + 2 * R + 0.1 * R, 5.0), 3: (2.0, 2.0)})
    for rid in (1, 3):
        w.set_driven(rid, True)
    full = SLOW.max_speed(w.dt)
    assert group.free_steps(ctl, 1, w.position(1), 3.0, (full, 0.0)) == 0
    far = group.free_steps(ctl, 3, w.position(3), 0.5, (0.0, full))
    assert far == int(0.5 / (full * w.dt))  # 6 steps of 0.08 m, then the last approach
    assert group.free_steps(ctl, 3, w.position(3), 8.0, (full, 0.0)) <= group._COAST_STEPS
