"""Robots tiny against r_v: the physics steps of a drive do not grow as R shrinks, and fast
movers neither tunnel through walls nor pass through each other."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from swarmphys import load_scenario, run_coverage
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.world.physics import World

ROOM = """name = "tiny"
boundary = [[0, 0], [10, 0], [10, 10], [0, 10]]
base_stations = [[5.0, 5.0]]
[robot]
radius = 1e-9
visibility = 3.0
"""


@pytest.fixture
def room(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(ROOM)
    return path


def test_a_tiny_radius_covers_the_room_in_as_many_steps_as_a_normal_one(room: Path) -> None:
    tiny = run_coverage(load_scenario(room)).metrics
    normal = run_coverage(load_scenario(room, radius=0.05)).metrics  # 0.8 R per step < r_v / 60
    assert tiny["complete"] and tiny["coverage_fraction"] >= 0.99
    # before, a step moved 0.8 R: 1e-9 would have needed ~1e11 steps per drive
    assert tiny["physics_steps"] <= 1.5 * normal["physics_steps"]
    assert tiny["robots"] <= 1.5 * normal["robots"]
    assert tiny["min_wall_clearance"] >= 0.9e-9 and tiny["min_pair_gap"] > 0


def test_fast_movers_cannot_pass_through_each_other() -> None:
    r = 1e-3
    disc = DiscRobot(r, min_travel=0.05)  # 50 radii per step
    assert disc.fast
    world = World([((-1.0, -1.0), (3.0, -1.0))], r)
    world.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    world.add_robot(2, *disc.build((2.0, 0.0), 0.0))
    ctl = Controller(world, disc, 3.0)
    steps = []
    ctl.hook = lambda: steps.append((world.position(1), world.position(2)))
    ctl.move_all({1: (2.0, 0.0), 2: (0.0, 0.0)})  # head on, each to the other's place
    for a, b in steps:
        assert math.dist(a, b) >= 2 * r * (1 - 0.05)  # never overlapping
    a, b = world.position(1), world.position(2)
    assert a[0] < b[0]  # still in their order: neither went through the other


def test_fast_movers_crossing_paths_do_not_overlap() -> None:
    r = 1e-3
    disc = DiscRobot(r, min_travel=0.05)
    world = World([], r)
    world.add_robot(1, *disc.build((0.0, 1.0), 0.0))
    world.add_robot(2, *disc.build((1.0, 0.0), 0.0))
    ctl = Controller(world, disc, 3.0)
    gaps: list[float] = []
    ctl.hook = lambda: gaps.append(math.dist(world.position(1), world.position(2)))
    ctl.move_all({1: (2.0, 1.0), 2: (1.0, 2.0)})  # both through (1, 1) at the same time
    assert min(gaps) >= 2 * r * (1 - 0.05)


def test_a_fast_mover_does_not_tunnel_through_a_wall() -> None:
    r = 1e-6
    disc = DiscRobot(r, min_travel=0.05)
    world = World([((1.0, -1.0), (1.0, 1.0))], r)
    world.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    ctl = Controller(world, disc, 3.0)
    res = ctl.test_drive(1, (2.0, 0.0), [])
    assert res.status == "wall"
    assert world.position(1)[0] < 1.0
