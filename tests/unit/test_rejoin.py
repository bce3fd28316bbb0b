"""A robot cut off from every base station drives back into sight of the network before the run
gives up on it as a split network."""

from __future__ import annotations

import math
import os

from swarmphys.phases.coverage import CoveragePhase
from tests.floors.builders import corridor

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


def test_a_robot_a_step_beyond_sight_rejoins_the_network() -> None:
    """Catches the run that ends "network split" when one robot stands just beyond r_v of the
    rest (a push left its link a hair too long): the rejoin step must drive it back into sight,
    and its slot must get a hop label again."""
    phase = CoveragePhase(corridor(1.0, 30.0, 0.1, 2.0), incremental=True, live_coverage=False)
    phase.run(None, max_cycles=40)  # a few robots down the corridor
    ep, planner = phase.episode, phase.planner
    slot = max((s for s in ep.robot_at if s not in ep.bases), key=lambda s: ep.slot_pos[s][0])
    rid = ep.robot_at[slot]
    others = [ep.world.position(r) for s, r in ep.robot_at.items() if s != slot]
    x = max(p[0] for p in others) + 1.2 * 2.0
    ep.world.place(rid, (x, 0.5))
    ep.slot_pos[slot] = (x, 0.5)
    phase.perception.observe([slot])
    assert slot not in planner.hop
    assert phase.deployment.rejoin({})
    assert slot in planner.hop
    here = ep.world.position(rid)
    assert min(math.dist(here, p) for p in others) < 2.0
