"""Redundant robots leaving the network (phases/removal.py, 8.1.3)."""

from __future__ import annotations

import math

import numpy as np

from swarmphys import load_scenario
from swarmphys.phases.coverage import CoveragePhase
from tests.floors.builders import room


def test_a_redundant_robot_cut_off_from_every_base_station_does_not_leave() -> None:
    """Catches a removal that reports a robot gone when it has no way home: a redundant robot
    whose piece of network no longer reaches a base station must stay, and the removal must say
    that nobody left (else the final clean-up, which removes until nobody leaves, never ends)."""
    sim = CoveragePhase(load_scenario("rect-25x20", p_rim=0.0))
    assert sim.run() == (True, "")
    ep, b = sim.episode, sim.planner.b
    (base,) = ep.bases
    # the linked triple farthest from the base station that does not touch its neighbours
    far = [
        (i, j, k)
        for i in b
        for j in b[i]
        for k in b[j]
        if i < j < k and k in b[i] and not {i, j, k} & (set(b[base]) | {base})
    ]
    tri = max(far, key=lambda t: sum(math.dist(ep.slot_pos[s], ep.bases[base]) for s in t))
    for s in sorted(ep.robot_at.keys() - {base, *tri}):  # every other robot fails: the triple is cut off
        sim.failures.fail(s)
    extra_slot = sim.planner.new_slot()  # a robot in the triple's middle sees nothing they do not
    extra = ep.spawn(tuple(np.mean([ep.slot_pos[s] for s in tri], axis=0)))
    ep.assign(extra_slot, extra)
    sim.perception.observe([extra_slot])
    assert sim.redundancy.candidates(sim.planner.b, sim.planner.bases) == [extra_slot]
    assert not sim.removal.remove_redundant(final=True)
    assert sim.removal.removed == 0
    assert ep.robot_at[extra_slot] == extra and extra in ep.world.robot_ids()


def test_a_removal_says_a_robot_left_only_when_one_did() -> None:
    """Catches a removal that reports a robot gone when its going would open a hole: each call
    of remove_redundant returns True exactly when the count of removed robots went up by one.
    (In this run, with failures, a robot that failed leaves a useless neighbour whose going
    would open a hole in the network's bearings: it is tried and stays.)"""
    sim = CoveragePhase(room(p_failure=1 / 3, seed=3, p_rim=1.0))
    removal = sim.removal
    calls: list[tuple[bool, bool, int]] = []  # (had candidates, returned, robots removed)
    remove = removal.remove_redundant

    def spy(final: bool = False) -> bool:
        had = bool(sim.redundancy.candidates(sim.planner.b, sim.planner.bases))
        before = removal.removed
        left = remove(final)
        calls.append((had, left, removal.removed - before))
        return left

    removal.remove_redundant = spy  # type: ignore[method-assign]
    complete, _ = sim.run()
    sim.finish(complete)
    assert all(left == (gone == 1) for _, left, gone in calls)
    assert any(had and gone == 0 for had, _, gone in calls)  # a candidate was tried and stayed
