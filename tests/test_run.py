"""Whole coverage runs: completion, ground-truth coverage, physical validity, termination."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys import load_scenario, run_coverage
from swarmphys.metrics import all_inside, free_space, min_pair_gap, wall_distances
from swarmphys.scenario import CoverageParams, RobotSpec, Scenario, validate
from swarmphys.state import state_dict, write_state

FLOORS = sorted((Path(__file__).parent / "floors").glob("*.toml"))
PEER = [f"sim_00{k}" for k in range(1, 9)] + ["sim_009_reachable", "sim_custom"]


def _assert_physical(result) -> None:
    scn = result.scenario
    pos = result.positions()
    R = scn.robot.radius
    assert min_pair_gap(pos, R) > -0.05 * R, "two bodies overlap"
    assert all_inside(scn, pos), "a body centre left free space"
    assert wall_distances(scn, pos).min() > 0.9 * R, "a body went into a wall"


def _assert_covered(source) -> None:
    """The run ends complete, sees >= 99 % of free space, forms one network, breaks no body."""
    result = run_coverage(load_scenario(source))
    m = result.metrics
    assert m["complete"], m["incomplete_reason"]
    assert m["coverage_fraction"] >= 0.99
    assert m["connected"]
    _assert_physical(result)


@pytest.mark.parametrize("floor", FLOORS, ids=lambda p: p.stem)
def test_unseen_floor_is_covered(floor: Path) -> None:
    _assert_covered(floor)


@pytest.mark.parametrize("name", PEER)
def test_peer_maps_terminate_covered(name: str) -> None:
    """The public peer livelocks on sim_002/006/008 and stops at 8 robots on sim_005."""
    _assert_covered(name)


def test_sealed_pockets_end_complete_but_report_truth() -> None:
    """sim_009 has two pockets sealed by its own obstacles: the algorithm's verdict and the
    ground truth disagree, and both are reported."""
    m = run_coverage(load_scenario("sim_009")).metrics
    assert m["complete"]
    assert 0.6 < m["coverage_fraction"] < 0.7


def test_efficiency_goals() -> None:
    small = run_coverage(load_scenario("rect-25x20")).metrics
    hall = run_coverage(load_scenario("hall-100x60")).metrics
    assert small["ratio"] <= 1.6 and small["coverage_fraction"] >= 0.99
    assert hall["ratio"] <= 1.3 and hall["coverage_fraction"] >= 0.99


def test_thesis_rules_reproduce_fig_8_7() -> None:
    """The thesis's own rules place about 45 robots in the 25 x 20 room (Fig. 8.7)."""
    m = run_coverage(load_scenario("rect-25x20", rules="thesis")).metrics
    assert m["complete"] and m["coverage_fraction"] >= 0.99
    assert 40 <= m["robots"] <= 52


def test_same_seed_same_run_other_seed_other_run() -> None:
    a = run_coverage(load_scenario("rect-25x20", seed=7))
    b = run_coverage(load_scenario("rect-25x20", seed=7))
    c = run_coverage(load_scenario("rect-25x20", seed=8))
    assert [(r.x, r.y) for r in a.robots] == [(r.x, r.y) for r in b.robots]
    assert a.metrics["physics_steps"] == b.metrics["physics_steps"]
    assert [(r.x, r.y) for r in a.robots] != [(r.x, r.y) for r in c.robots]


def test_out_of_robots_is_incomplete_with_reason() -> None:
    m = run_coverage(load_scenario("rect-25x20", max_robots=5)).metrics
    assert not m["complete"]
    assert "max_robots" in m["incomplete_reason"]
    assert m["robots"] == 6  # five emitted, plus the base station robot


def test_state_file_round_trip(tmp_path: Path) -> None:
    result = run_coverage(load_scenario("rect-25x20"))
    path = write_state(result, tmp_path / "s.json")
    data = json.loads(path.read_text())
    assert data["format"] == "swarmphys-state/1" and data["scenario"] == "rect-25x20"
    assert data["robot"] == {"radius": 0.25, "visibility": 5.0}
    m = data["metrics"]
    for key in (
        "complete",
        "robots",
        "deployed",
        "removed",
        "failed",
        "steps",
        "coverage_fraction",
        "bound_n_mc",
        "wall_time_s",
    ):
        assert key in m
    assert m["bound_n_mc"] == 21
    assert m["robots"] == len(data["robots"]) == m["deployed"] - m["removed"] - m["failed"]
    ids = {r["id"] for r in data["robots"]}
    assert sum(r["base_station"] for r in data["robots"]) == 1
    assert all(a in ids and b in ids for a, b in data["edges"])
    # the edges are the true neighbour relation: closer than r_v (no walls in this room)
    xy = {r["id"]: (r["x"], r["y"]) for r in data["robots"]}
    assert all(math.dist(xy[a], xy[b]) < 5.0 for a, b in data["edges"])
    assert data["dispatch"] == {}
    assert list(tmp_path.iterdir()) == [path]  # nothing half-written left behind
    assert state_dict(result)["metrics"] == m


# Every bundled floor without a narrow passage (sb's are entered too; sa2 is the thesis's own
# failure case, Fig. 9.5, with openings narrower than r_v + phi).
BUNDLED = ["rect-25x20", "rect-99x65", "hall-100x60", "sa1", "sa3", "sb", "sc", "s3"]


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_scenarios_are_covered(name: str) -> None:
    _assert_covered(name)


def test_thesis_failure_case_sa2_is_mostly_covered() -> None:
    m = run_coverage(load_scenario("sa2")).metrics
    assert m["complete"] and m["coverage_fraction"] >= 0.95


@settings(max_examples=int(os.environ.get("SWARMPHYS_EXAMPLES", "8")), deadline=None)
@given(
    w=st.floats(12, 30),
    h=st.floats(10, 24),
    pillars=st.lists(
        st.tuples(st.floats(0.15, 0.85), st.floats(0.15, 0.85), st.floats(0.5, 2.5)), max_size=4
    ),
    seed=st.integers(0, 1000),
)
def test_random_rooms_with_pillars_are_covered(w, h, pillars, seed) -> None:
    """Floors nobody tuned on: a room with square pillars placed at random (kept off the base)."""
    base = (w / 2, h / 2)
    obstacles = []
    for fx, fy, size in pillars:
        x, y = fx * w, fy * h
        if abs(x - base[0]) < size + 1.0 and abs(y - base[1]) < size + 1.0:
            continue
        obstacles.append(
            (
                (x - size / 2, y - size / 2),
                (x + size / 2, y - size / 2),
                (x + size / 2, y + size / 2),
                (x - size / 2, y + size / 2),
            )
        )
    scn = Scenario(
        name="random",
        boundary=((0, 0), (w, 0), (w, h), (0, h)),
        base_stations=(base,),
        robot=RobotSpec(0.1, 2.5),
        obstacles=tuple(obstacles),
        coverage=CoverageParams(seed=seed),
    )
    result = run_coverage(validate(scn))
    m = result.metrics
    assert m["complete"], m["incomplete_reason"]
    # pillars may seal a pocket off: judge coverage on what the base can reach
    assert m["coverage_fraction"] >= 0.99 * _reachable_fraction(scn)
    _assert_physical(result)


def _reachable_fraction(scn) -> float:
    """Share of free space connected to the base station through gaps a robot fits through."""
    from shapely.geometry import Point

    free = free_space(scn).buffer(-scn.robot.radius)
    parts = getattr(free, "geoms", [free])
    reach = [p for p in parts if p.distance(Point(scn.base_stations[0])) < 1e-9]
    return min(
        1.0,
        sum(
            p.buffer(scn.robot.radius + scn.robot.visibility).intersection(free_space(scn)).area
            for p in reach
        )
        / free_space(scn).area,
    )
