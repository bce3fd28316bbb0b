"""Base stations that work at the same time (8.1.5, 9.4)."""

from __future__ import annotations

from dataclasses import replace

import networkx as nx

from swarmphys import load_scenario, run_coverage
from swarmphys.algorithms.coverage import CoveragePlanner, GapItem
from swarmphys.scenario import validate
from swarmphys.simulation import Simulation


def test_each_base_station_gets_its_own_item_in_a_round() -> None:
    p = CoveragePlanner()
    a, b = p.new_slot(base=True), p.new_slot(base=True)
    p.observe({a: {}, b: {}})  # two lone robots that do not see each other
    both = p.next_round(parallel=True)
    assert sorted(e.path[0] for e in both) == [a, b]
    assert all(isinstance(e.item, GapItem) for e in both)
    assert p.cycle == 1  # one step for both
    one = CoveragePlanner()
    a1, _ = one.new_slot(base=True), one.new_slot(base=True)
    one.observe({a1: {}, a1 + 1: {}})
    assert len(one.next_round(parallel=False)) == 1


def _floor(*bases: tuple[float, float]):
    base = load_scenario("hall-100x60", max_robots=400)
    return validate(replace(base, boundary=((0, 0), (50, 0), (50, 30), (0, 30)), base_stations=bases))


def test_two_sources_push_in_the_same_physics_steps_and_merge() -> None:
    sim = Simulation(_floor((12.5, 15.0), (37.5, 15.0)))
    source: dict[int, int] = {}
    spawn = sim._spawn

    def tagged(p, base=False):
        rid = spawn(p, base)
        source[rid] = sim.scn.base_stations.index(p)
        return rid

    sim._spawn = tagged
    both_moving = []

    def hook() -> None:
        moving = {source[r] for r in sim.moving if r in source and sim.world.is_driven(r)}
        if moving == {0, 1}:
            both_moving.append(sim.world.steps)

    sim.controller.hook = hook
    assert sim.run() == (True, "")
    assert len(both_moving) > 100  # robots from both bases moved in the same physics steps
    g = nx.Graph()
    g.add_nodes_from(sim.robot_at)
    g.add_edges_from((s, n) for s, ns in sim.planner.b.items() for n in ns)
    assert nx.is_connected(g)  # the two networks merged into one
    assert {sim.planner.root(s) for s in sim.robot_at} == set(sim.bases)


def test_two_sources_on_a_symmetric_floor_need_about_half_the_steps() -> None:
    one = run_coverage(_floor((25.0, 15.0))).metrics
    two = _floor((12.5, 15.0), (37.5, 15.0))
    par = run_coverage(two).metrics
    seq = run_coverage(two.with_overrides(parallel_bases=False)).metrics
    assert one["complete"] and par["complete"] and seq["complete"]
    assert par["steps"] <= 0.6 * one["steps"]
    assert seq["steps"] >= 0.9 * one["steps"]  # one at a time, two sources save nothing
