"""Walls already followed, on whole runs: in an open room a robot's walls close its other second
chances unrun and nothing else changes; on a floor with rooms behind doors nothing is lost."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmphys import load_scenario
from swarmphys.phases.coverage import CoveragePhase, assess

pytestmark = pytest.mark.slow
ROOMS = str(Path(__file__).resolve().parent.parent / "floors" / "corridor-rooms.toml")


def _run(name: str, **over: object) -> tuple[dict, list[tuple[float, float]], int]:
    sim = CoveragePhase(load_scenario(name, **over))
    chances = 0
    try_ = sim.deployment.try_drive

    def drive(exp, try_=try_):
        nonlocal chances
        chances += bool(exp.follow)
        return try_(exp)

    sim.deployment.try_drive = drive
    assert sim.run() == (True, "")
    m = assess(sim, True, "", 0.0).metrics
    where = sorted(tuple(np.round(sim.episode.world.position(r), 6)) for r in sim.episode.robot_at.values())
    return m, where, chances


def test_in_an_open_room_followed_walls_close_second_chances_and_move_no_robot() -> None:
    """Mistake caught: a memory that closes second chances which would have placed a robot, or
    that changes where robots stand; rect-25x20 has nothing behind its walls, so no second
    chance places one there and every robot must stand where it stands without the memory."""
    on, where_on, _ = _run("rect-25x20", second_chances_at_once=1)
    off, where_off, _ = _run("rect-25x20", second_chances_at_once=1, skip_followed_walls=False)
    assert off["second_chances_followed"] == 0 and on["second_chances_followed"] >= 15
    assert where_on == where_off and on["coverage_fraction"] == off["coverage_fraction"] == 1.0
    assert on["second_chance_drives"] + on["second_chances_followed"] <= off["second_chance_drives"]
    assert on["physics_steps"] < 0.8 * off["physics_steps"]


def test_rooms_behind_doors_are_still_entered() -> None:
    """Mistake caught: a wall remembered past a door frame (the wall turned away there), which
    would close the second chance that finds the door: the floor of corridors and rooms behind
    doors is covered as without the memory."""
    on, _, _ = _run(ROOMS)
    off, _, _ = _run(ROOMS, skip_followed_walls=False)
    assert on["coverage_fraction"] == off["coverage_fraction"] == 1.0
    assert on["second_chances_followed"] > 0
    assert on["robots"] <= off["robots"] + 1
