"""Robot failures (8.1.4): dead bodies stay, holes are found (frontier or whole-graph check)
and refilled, pushes go round the dead."""

from __future__ import annotations

import math

import networkx as nx
import pytest

from swarmphys import load_scenario, run_coverage
from swarmphys.analysis.metrics import coverage_fraction
from swarmphys.bodies.disc import DiscRobot
from swarmphys.control.drives import Controller
from swarmphys.phases.coverage import CoveragePhase
from swarmphys.state import state_dict
from swarmphys.world.physics import World


def _interior(sim: CoveragePhase) -> int:
    """A slot (not a base) whose robot is farthest from every wall of the 25 x 20 room."""

    def clearance(s: int) -> float:
        x, y = sim.episode.slot_pos[s]
        return min(x, 25 - x, y, 20 - y)

    return max((s for s in sim.episode.robot_at if s not in sim.episode.bases), key=clearance)


def test_a_failed_robots_hole_is_refilled_and_its_body_stays() -> None:
    sim = CoveragePhase(load_scenario("rect-25x20", p_rim=0.0))
    assert sim.run() == (True, "")
    slot = _interior(sim)
    neighbours = sorted(sim.planner.b[slot])
    deployed = sim.episode.deployed
    rid = sim.failures.fail(slot)
    where = sim.episode.world.position(rid)
    # its neighbours noticed: the link is gone and they see open sides facing the hole
    assert all(slot not in sim.planner.b[n] for n in neighbours)
    assert sim.planner.open_items() > 0
    assert sim.run() == (True, "")
    assert sim.episode.deployed > deployed  # robots were deployed into the hole
    new = [
        r
        for r in sim.episode.placed_robots()
        if r > max(sim.episode.dead) or r not in (sim.episode.robot_at.values())
    ]
    assert new
    nearest = min(math.dist(sim.episode.world.position(r), where) for r in sim.episode.robot_at.values())
    assert nearest < 0.5 * sim.scn.robot.visibility  # a live robot stands by the dead one
    assert (
        rid in sim.episode.world.robot_ids() and sim.episode.world.position(rid) == where
    )  # the body is still there
    assert not sim.episode.world.is_driven(rid)  # parked STATIC
    snap = sim.episode.snapshot()
    assert not snap.alive[list(snap.ids).index(rid)]


def test_a_failure_far_from_the_frontier_waits_for_the_whole_graph_check() -> None:
    scn = load_scenario("hall-100x60", p_rim=0.0, full_check_every=10_000)
    sim = CoveragePhase(scn)
    sim.run(max_cycles=150)
    planner = sim.planner
    deep = min(
        (s for s in sim.episode.robot_at if s not in sim.episode.bases and len(planner.b[s]) >= 6),
        key=lambda s: planner.hop[s],
    )
    assert planner.hop[deep] <= planner.f_distance() - 3
    queued = planner.open_items()
    sim.failures.fail(deep)
    assert planner.open_items() == queued  # the frontier-only computation did not look there
    assert planner.full_check() > 0  # the whole-graph check finds the hole


def test_without_the_forgetting_factor_the_hole_is_seen_at_once() -> None:
    scn = load_scenario("hall-100x60", p_rim=0.0, full_check_every=10_000, frontier_only=False)
    sim = CoveragePhase(scn)
    sim.run(max_cycles=150)
    deep = min(
        (s for s in sim.episode.robot_at if s not in sim.episode.bases and len(sim.planner.b[s]) >= 6),
        key=lambda s: sim.planner.hop[s],
    )
    queued = sim.planner.open_items()
    sim.failures.fail(deep)
    assert sim.planner.open_items() > queued


@pytest.mark.parametrize("rules", ["swarmphys", "thesis"])
def test_runs_with_failures_complete_and_report_the_dead(rules: str) -> None:
    result = run_coverage(load_scenario("rect-25x20", rules=rules, p_failure=1 / 3, seed=2))
    m = result.metrics
    assert m["complete"], m["incomplete_reason"]
    assert m["failed"] > 3
    data = state_dict(result)
    dead = [r for r in data["robots"] if not r["alive"]]
    assert len(dead) == m["failed"]
    assert m["robots"] == m["deployed"] - m["removed"] - m["failed"] == len(data["robots"]) - len(dead)
    alive = [(r["x"], r["y"]) for r in data["robots"] if r["alive"]]
    # coverage counts only the alive robots, and they alone cover the room
    assert m["coverage_fraction"] == pytest.approx(coverage_fraction(result.scenario, alive), abs=1e-6)
    assert m["coverage_fraction"] >= 0.99
    ids = {r["id"] for r in dead}
    assert all(a not in ids and b not in ids for a, b in data["edges"])  # the dead link nobody
    g = nx.Graph(data["edges"])
    assert nx.is_connected(g)
    assert m["min_pair_gap"] > -0.05 * result.scenario.robot.radius  # nothing drove into a body


def test_a_push_goes_round_a_dead_body() -> None:
    r = 0.25
    world = World([], r)
    disc = DiscRobot(r)
    world.add_robot(1, *disc.build((0.0, 0.0), 0.0))
    world.add_robot(2, *disc.build((2.0, 0.0), 0.0))  # in the way, resting (dead)
    ctl = Controller(world, disc, 5.0)
    assert not ctl.move_all({1: (4.0, 0.0)})[1]  # straight at it: stuck behind the body
    stuck = world.position(1)
    assert stuck[0] < 2.0 - 2 * r + 0.01
    assert ctl.move_all({1: (4.0, 0.0)}, avoid=True)[1]  # going round it
    assert math.dist(world.position(1), (4.0, 0.0)) <= ctl.tolerance
    assert world.position(2) == (2.0, 0.0)
