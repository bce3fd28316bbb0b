"""Redundant robots leaving the network (phases/removal.py, 8.1.3)."""

from __future__ import annotations

import math

import numpy as np

from swarmphys import load_scenario
from swarmphys.phases.coverage import CoveragePhase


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
