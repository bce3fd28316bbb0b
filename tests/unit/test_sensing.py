"""Tests of swarmphys.world.sensing: who sees whom (range, walls) and bearings in each robot's own frame."""

from __future__ import annotations

import math

import pytest

from swarmphys.bodies.disc import DiscRobot
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera, wrap_angle

R = 0.1
R_V = 3.0
# An L-shaped wall: two segments meeting at the corner (0, 0); its inside is the quadrant x, y > 0.
L_WALL = [((0.0, 0.0), (10.0, 0.0)), ((0.0, 0.0), (0.0, 10.0))]


def make(positions: dict[int, tuple[float, float]], walls=(), headings=None, r_v: float = R_V):
    w = World(list(walls), R)
    disc = DiscRobot(R)
    for rid, p in positions.items():
        w.add_robot(rid, *disc.build(p, (headings or {}).get(rid, 0.0)))
    return w, Camera(w, r_v)


def _mod(a: float) -> float:
    return a % (2.0 * math.pi)


def test_wall_corner_blocks_only_segments_that_cut_it():
    pos = {
        1: (1.5, -0.5),  # below the x arm
        2: (-0.5, 1.5),  # left of the y arm: segment 1-2 crosses the x arm at (1, 0)
        3: (0.5, -1.0),  # below the x arm
        4: (-1.0, 0.5),  # left of the y arm: segment 3-4 (x + y = -0.5) passes outside the corner
        5: (1.0, 1.0),  # inside the L
    }
    w, cam = make(pos, L_WALL)
    assert math.dist(pos[1], pos[2]) < R_V and math.dist(pos[3], pos[4]) < R_V
    assert not w.line_of_sight(pos[1], pos[2])
    assert w.line_of_sight(pos[3], pos[4])
    assert 2 not in cam.neighbours(1) and 1 not in cam.neighbours(2)
    assert 4 in cam.neighbours(3) and 3 in cam.neighbours(4)
    # Every robot outside the L is cut off from the one inside it.
    assert cam.neighbours(5) == []
    assert cam.neighbours(1) == [3]  # 1-4 crosses the x arm at (0.25, 0)
    assert cam.neighbours(3) == [1, 4]  # 3-2 crosses the x arm at (0.1, 0)
    assert cam.neighbours(4) == [2, 3]


def test_without_the_walls_everyone_in_range_is_a_neighbour():
    pos = {1: (1.5, -0.5), 2: (-0.5, 1.5), 3: (0.5, -1.0), 4: (-1.0, 0.5), 5: (1.0, 1.0)}
    _, cam = make(pos)
    assert cam.neighbours(1) == [2, 3, 4, 5]
    assert cam.neighbours(5) == [1, 2, 3, 4]


def test_robots_do_not_occlude_each_other():
    pos = {1: (0.0, 5.0), 2: (1.0, 5.0), 3: (2.0, 5.0)}  # collinear, the middle one in the way
    _, cam = make(pos)
    assert cam.neighbours(1) == [2, 3]
    assert cam.neighbours(3) == [1, 2]
    b = cam.perceive(1).bearings
    assert b[2] == pytest.approx(0.0) and b[3] == pytest.approx(0.0)


@pytest.mark.parametrize("r_v", [0.5, 3.0, 40.0])
@pytest.mark.parametrize("angle", [0.0, 0.7, -2.3])
def test_neighbours_need_distance_strictly_below_range(r_v, angle):
    u = (math.cos(angle), math.sin(angle))
    pos = {
        1: (0.0, 0.0),
        2: (0.99 * r_v * u[0], 0.99 * r_v * u[1]),
        3: (-1.01 * r_v * u[0], -1.01 * r_v * u[1]),
    }
    _, cam = make(pos, r_v=r_v)
    assert cam.neighbours(1) == [2]
    assert cam.neighbours(2) == [1]
    assert cam.neighbours(3) == []


def test_a_robot_does_not_see_itself_and_isolated_robot_sees_nobody():
    _, cam = make({1: (0.0, 0.0), 2: (10.0, 0.0)})
    assert cam.neighbours(1) == []
    assert cam.perceive(1).bearings == {}


def test_bearings_are_true_directions_at_heading_zero():
    pos = {1: (0.0, 0.0), 2: (1.0, 0.0), 3: (0.0, 1.0), 4: (-1.0, -1.0)}
    _, cam = make(pos)
    b = cam.perceive(1).bearings
    assert set(b) == {2, 3, 4}
    assert b[2] == pytest.approx(0.0)
    assert b[3] == pytest.approx(math.pi / 2)
    assert b[4] == pytest.approx(-3 * math.pi / 4)
    assert all(-math.pi <= x < math.pi for x in b.values())


@pytest.mark.parametrize("a", [0.3, math.pi / 2, 2.9, -1.7, 7.0])
def test_rotating_a_robot_shifts_only_its_own_bearings(a):
    pos = {1: (0.0, 0.0), 2: (1.0, 0.2), 3: (-0.4, 1.1), 4: (0.3, -1.2)}
    heads = {1: 0.4, 2: -1.0, 3: 2.0, 4: 0.0}
    w, cam = make(pos, headings=heads)
    before = {r: cam.perceive(r).bearings for r in pos}
    w.set_angle(1, heads[1] + a)
    after = {r: cam.perceive(r).bearings for r in pos}
    assert set(after[1]) == set(before[1]) == {2, 3, 4}
    for o, x in before[1].items():
        assert _mod(after[1][o] - (x - a) + 1e-12) == pytest.approx(1e-12, abs=1e-9)
        assert -math.pi <= after[1][o] < math.pi
    for r in (2, 3, 4):
        assert after[r] == before[r]


def test_perception_is_bearing_of_true_direction_minus_heading():
    pos = {1: (2.0, 1.0), 2: (2.5, 3.0)}
    heading = 1.234
    _, cam = make(pos, headings={1: heading})
    per = cam.perceive(1)
    assert per.robot == 1
    true = math.atan2(3.0 - 1.0, 2.5 - 2.0)
    assert per.bearings[2] == pytest.approx(wrap_angle(true - heading))


def test_wrap_angle_range():
    for a in (-10.0, -math.pi, 0.0, math.pi, 3 * math.pi, 10.0):
        x = wrap_angle(a)
        assert -math.pi <= x < math.pi
        assert _mod(x - a + 1e-12) == pytest.approx(1e-12, abs=1e-9)
