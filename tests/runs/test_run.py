"""Whole coverage runs: completion, ground-truth coverage, physical validity, termination."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from swarmphys import bundled_scenarios, load_scenario, run_coverage
from swarmphys.analysis.metrics import all_inside, free_space, min_pair_gap, wall_distances
from swarmphys.cli.summary import certificate_clause
from swarmphys.phases.coverage import CoveragePhase, assess
from swarmphys.phases.results import CoverageResult
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate
from swarmphys.state import state_dict, write_state
from tests.runs.shared import cached_run

# One worker runs this module (xdist --dist loadgroup), so its tests share each cached run.
pytestmark = pytest.mark.xdist_group("test_run")

FLOORS = sorted((Path(__file__).parents[1] / "floors").glob("*.toml"))
PEER = [f"sim_00{k}" for k in range(1, 9)] + ["sim_009_reachable", "sim_custom"]


def _run(source: str | Path, rules: str = "swarmphys") -> CoverageResult:
    """One run per scenario and rules for the whole module (a run is a pure function of them)."""
    return _cached_run(str(source), rules)


def _cached_run(source: str, rules: str) -> CoverageResult:
    return cached_run(source, rules)


def _assert_physical(result) -> None:
    scn = result.scenario
    pos = result.positions()
    R = scn.robot.radius
    assert min_pair_gap(pos, R) > -0.05 * R, "two bodies overlap"
    assert all_inside(scn, pos), "a body centre left free space"
    assert wall_distances(scn, pos).min() > 0.9 * R, "a body went into a wall"


def _assert_covered(source) -> None:
    """The run ends complete, sees >= 99 % of free space, forms one network, breaks no body."""
    result = _run(source)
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


# Today's figures (benchmarks/ratios.py --floors, seed 1): robots at the end and ground-truth
# coverage. A regression guard, not a goal: update it on purpose, in the same commit, when the
# rules change (better or worse), and say so in the commit message.
TODAY = [
    ("rect-25x20", "swarmphys", 25, 1.0),
    ("hall-100x60", "swarmphys", 291, 1.0),
    ("sim_006", "swarmphys", 81, 1.0),
    ("sa2", "swarmphys", 12, 0.9932),  # the thesis's failure case (Fig. 9.5): openings < r_v + phi
    ("rect-25x20", "thesis", 41, 1.0),
]


@pytest.mark.parametrize("name, rules, robots, coverage", TODAY, ids=lambda v: str(v))
def test_efficiency_regression_guard(name: str, rules: str, robots: int, coverage: float) -> None:
    """Robots within 4 % (at least one robot) of today's count, coverage no lower than today's:
    a controller or planner change that costs a few percent more robots fails here."""
    m = _run(name, rules).metrics
    assert m["complete"], m["incomplete_reason"]
    assert abs(m["robots"] - robots) <= max(1, int(0.04 * robots)), (m["robots"], robots)
    assert m["coverage_fraction"] >= coverage - 5e-4


def test_thesis_rules_reproduce_fig_8_7() -> None:
    """The thesis's own rules place about 45 robots in the 25 x 20 room (Fig. 8.7)."""
    m = _run("rect-25x20", "thesis").metrics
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
    result = _run("rect-25x20")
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
    """Fig. 9.5's floor, whose openings are narrower than r_v + phi: the swarmphys rules still
    see 99.3 % of it with 12 robots, the thesis rules 99.99 % with 23 (see the README)."""
    assert _run("sa2").metrics["complete"] and _run("sa2").metrics["coverage_fraction"] >= 0.993
    thesis = _run("sa2", "thesis").metrics
    assert thesis["complete"] and thesis["coverage_fraction"] >= 0.999


@settings(max_examples=int(os.environ.get("SWARMPHYS_EXAMPLES", "8")), deadline=None)
@given(
    w=st.floats(12, 30),
    h=st.floats(10, 24),
    pillars=st.lists(
        st.tuples(st.floats(0.15, 0.85), st.floats(0.15, 0.85), st.floats(0.5, 2.5)), max_size=4
    ),
    seed=st.integers(0, 1000),
)
# Pockets between a pillar and a wall or corner that rules that closed a side at the first wall never entered
# (coverage 0.980, 0.950 and 0.983, "complete"): found at more examples than the default.
@example(w=12.0, h=13.0, pillars=[(0.8125, 0.8125, 2.0)], seed=1)
@example(w=12.0, h=10.0, pillars=[(0.8125, 0.25, 2.5)], seed=1)
@example(w=12.0, h=10.0, pillars=[(0.84375, 0.1875, 1.0)], seed=0)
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


# -- connected: a split network is reported ---------------------------------------------------


def _components(ids, linked) -> list[set[int]]:
    """Groups of robots joined by chains of pairs for which linked(a, b) holds (union-find)."""
    parent = {r: r for r in ids}

    def root(r: int) -> int:
        while parent[r] != r:
            r = parent[r]
        return r

    ordered = sorted(ids)
    for i, a in enumerate(ordered):
        for b in ordered[i + 1 :]:
            if linked(a, b):
                parent[root(a)] = root(b)
    groups: dict[int, set[int]] = {}
    for r in ordered:
        groups.setdefault(root(r), set()).add(r)
    return list(groups.values())


def _covered_then_cut(scn: Scenario, cut) -> tuple[dict, dict, list[set[int]], set[int]]:
    """Cover `scn`, then remove every robot whose position satisfies `cut`; the metrics before
    and after, the components after (by hand) and the base robots."""
    sim = CoveragePhase(scn)
    for _ in range(2000):  # a bound, so a planner that never runs dry fails instead of hanging
        if (exp := sim.planner.next_expansion()) is None:
            break
        sim.deployment.cycle(exp)
    else:
        pytest.fail("coverage still running after 2000 cycles")
    before = assess(sim, True, "", 0.0).metrics
    for slot, rid in list(sim.episode.robot_at.items()):
        if rid not in sim.episode.base_robots and cut(*sim.episode.world.position(rid)):
            sim.episode.world.remove_robot(rid)
            del sim.episode.robot_at[slot], sim.episode.slot_of[rid]
    after = assess(sim, True, "", 0.0).metrics
    at = {rid: sim.episode.world.position(rid) for rid in sim.episode.robot_at.values()}
    # no inner walls on these floors: robots closer than r_v see each other
    parts = _components(at, lambda a, b: math.dist(at[a], at[b]) < scn.robot.visibility)
    return before, after, parts, sim.episode.base_robots


def _room(w: float, h: float, bases) -> Scenario:
    return validate(
        Scenario(
            name="room",
            boundary=((0, 0), (w, 0), (w, h), (0, h)),
            base_stations=tuple(bases),
            robot=RobotSpec(0.1, 2.0),
        )
    )


def test_a_corridor_cut_in_two_is_not_connected() -> None:
    before, after, parts, _ = _covered_then_cut(_room(24.0, 2.0, [(1.0, 1.0)]), lambda x, y: 11 < x < 14)
    assert before["connected"]
    assert len(parts) == 2  # the band removed is wider than r_v: two pieces
    assert after["robots"] == sum(map(len, parts)) and not after["connected"]


def test_a_piece_split_off_two_merged_base_networks_is_not_connected() -> None:
    """Two base stations in one room: their networks merge (one component for two bases, fine);
    a band cut off near the east wall leaves a second component with no base station in it,
    which is split off even though components do not outnumber base stations."""
    scn = _room(24.0, 6.0, [(5.0, 3.0), (14.0, 3.0)])
    before, after, parts, bases = _covered_then_cut(scn, lambda x, y: 19 < x < 21.5)
    assert before["connected"]
    assert len(parts) == 2 and sum(1 for p in parts if bases & p) == 1
    assert not after["connected"]


def test_two_rooms_with_a_base_each_are_connected() -> None:
    """A wall splits the room; each half has its own base station: two components, each with
    its base, is a connected deployment."""
    scn = validate(
        Scenario(
            name="two-rooms",
            boundary=((0, 0), (16, 0), (16, 5), (0, 5)),
            base_stations=((4.0, 2.5), (12.0, 2.5)),
            robot=RobotSpec(0.1, 2.0),
            obstacles=(((7.9, 0), (8.1, 0), (8.1, 5), (7.9, 5)),),
        )
    )
    result = run_coverage(scn)
    at = {r.id: (r.x, r.y) for r in result.robots}
    parts = _components(at, lambda a, b: math.dist(at[a], at[b]) < 2.0 and (at[a][0] < 8) == (at[b][0] < 8))
    assert len(parts) == 2 and all(len(p) > 5 for p in parts)
    assert result.metrics["connected"] and result.metrics["complete"]


# The certificate against measured coverage, on the same runs as the tests above (one cache).
REAL_MAPS = ("gdc-3ne", "aws-hospital", "ipa-apartment", "aws-bookstore")


@pytest.mark.parametrize("name", sorted(n for n in bundled_scenarios() if n not in REAL_MAPS))
def test_the_certificate_is_claimed_only_where_coverage_is_measured_complete(name: str) -> None:
    """Mistake caught: "no coverage hole" said of a run whose measured coverage missed the goal
    (one robot in a large room has b0 = 1, b1 = 0 too)."""
    m = cached_run(name).metrics  # the coverage phase's figures (events run after them)
    clause = certificate_clause(m) or ""
    covered = m.get("coverage_reachable", m["coverage_fraction"])
    if clause.endswith("no coverage hole"):
        assert m["complete"] and covered >= 0.99, (name, covered)
    if not m["complete"]:
        assert "no certificate" in clause


@pytest.mark.parametrize("name", ["rect-25x20", "sim_006", "s3"])
def test_every_drive_is_counted_once_as_a_first_try_or_a_second_chance(name: str) -> None:
    """Mistake caught: a drive counted twice, or a step of second chances counted as first drives
    (what the S_3 table splits its steps by). Every drive placed a robot, was rejected, was put
    off to a later step (a second chance that met another driver of its step, or a second robot
    from one base in a step), or (several base stations) was accepted and taken back; a step of
    second chances holds at least one of them; with second chances off there are none."""
    m = cached_run(name).metrics
    placed = m["deployed"] - len(load_scenario(name).base_stations)
    drives = m["drives_rejected"] + placed + m.get("retracted", 0) + m["second_chances_deferred"]
    assert m["first_drives"] + m["second_chance_drives"] == drives
    assert 0 < m["second_chance_steps"] <= m["second_chance_drives"]
    bases = len(load_scenario(name).base_stations)  # (first drives: at most one a base a step)
    assert m["second_chance_steps"] + math.ceil(m["first_drives"] / bases) <= m["steps"]
    off = run_coverage(load_scenario(name, second_chances=False)).metrics
    assert off["second_chance_drives"] == off["second_chance_steps"] == 0
    assert off["first_drives"] == off["drives_rejected"] + off["deployed"] - len(
        load_scenario(name).base_stations
    )
