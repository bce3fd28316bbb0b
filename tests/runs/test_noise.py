"""Bearing noise (beyond the thesis) and placement noise (footnote 6 of 8.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmphys import load_scenario, run_coverage
from swarmphys.algorithms.rips import side_of, uncovered_sides
from swarmphys.bodies.disc import DiscRobot
from swarmphys.phases.coverage import CoveragePhase, angle_tolerance
from swarmphys.world.physics import World
from swarmphys.world.sensing import Camera


def _world() -> World:
    w = World([], 0.1)
    disc = DiscRobot(0.1)
    for rid, (x, y, a) in enumerate([(0, 0, 0.3), (2, 1, -1.0), (-1, 2.5, 2.0), (1.5, -2, 0.0)], start=1):
        w.add_robot(rid, *disc.build((x, y), a))
    return w


def test_zero_bearing_noise_is_exact_and_draws_nothing() -> None:
    w = _world()
    rng = np.random.default_rng(5)
    state = rng.bit_generator.state
    cam = Camera(w, 5.0, 0.0, rng)
    for rid in w.robot_ids():
        px, py = w.position(rid)
        for o, b in cam.perceive(rid).bearings.items():
            ox, oy = w.position(o)
            want = (math.atan2(oy - py, ox - px) - w.angle(rid) + math.pi) % (2 * math.pi) - math.pi
            assert b == want  # bit for bit the exact bearing
    assert rng.bit_generator.state == state
    # and the planner's degenerate-angle tolerance is the exact one (1e-9 rad)
    assert angle_tolerance(0.0) == 1e-9


def test_bearing_noise_has_the_asked_standard_deviation() -> None:
    w = _world()
    sigma = math.radians(3.0)
    cam = Camera(w, 5.0, sigma, np.random.default_rng(1))
    exact = Camera(w, 5.0).perceive(1).bearings
    errs = []
    for _ in range(3000):
        got = cam.perceive(1).bearings
        errs += [(got[o] - exact[o] + math.pi) % (2 * math.pi) - math.pi for o in exact]
    assert abs(np.mean(errs)) < 0.1 * sigma
    assert np.std(errs) == pytest.approx(sigma, rel=0.05)


def test_a_near_collinear_robot_covers_no_side_under_the_noise_tolerance() -> None:
    # k is 2 degrees off the line i-j: exact bearings put it on one side; 3 deg noise cannot tell
    b = {1: {2: 0.0, 3: math.radians(2.0)}, 2: {1: math.pi, 3: math.pi}, 3: {1: math.pi, 2: 0.0}}
    assert side_of(b, 1, 2, 3) == 1
    assert uncovered_sides(b, 1, 2) == [-1]
    tol = angle_tolerance(math.radians(1.0))
    assert side_of(b, 1, 2, 3, tol) == 0
    assert uncovered_sides(b, 1, 2, tol) == [1, -1]  # both sides stay open: no false cover


def test_same_seed_same_noisy_run_and_noise_changes_the_run() -> None:
    scn = load_scenario("rect-25x20", bearing_noise=math.radians(3), placement_noise=0.1)
    a, b = run_coverage(scn), run_coverage(scn)
    assert [(r.x, r.y) for r in a.robots] == [(r.x, r.y) for r in b.robots]
    exact = run_coverage(load_scenario("rect-25x20"))
    assert [(r.x, r.y) for r in a.robots] != [(r.x, r.y) for r in exact.robots]


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_noisy_runs_complete_connected_and_covered(rules: str) -> None:
    for kw in ({"bearing_noise": math.radians(3)}, {"placement_noise": 0.05 * 5.0}):
        m = run_coverage(load_scenario("rect-25x20", rules=rules, **kw)).metrics
        assert m["complete"] and m["connected"], (kw, m["incomplete_reason"])
        assert m["coverage_fraction"] >= 0.99


def test_placement_noise_makes_the_controller_miss_by_r_p() -> None:
    r_p = 0.3
    sim = CoveragePhase(load_scenario("hall-100x60", placement_noise=r_p, rules="thesis"))
    misses = []
    orig_goal, orig_drive = sim.controller.goal, sim.controller.test_drive
    last: list[tuple[float, float]] = []

    def goal(*a, **k):
        last[:] = [orig_goal(*a, **k)]
        return last[0]

    def drive(rid, target, keep, **k):
        misses.append(np.subtract(target, last[0]))
        return orig_drive(rid, target, keep, **k)

    sim.controller.goal, sim.controller.test_drive = goal, drive
    sim.run(max_cycles=150)
    m = np.array(misses)
    assert len(m) >= 140
    assert np.abs(m.mean(axis=0)).max() < 4 * r_p / math.sqrt(len(m))
    assert m.std(axis=0) == pytest.approx([r_p, r_p], rel=0.2)
