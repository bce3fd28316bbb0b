"""Deployment steps (phases/deployment.py) on a small corridor: how a robot cut off from the
network drives back into sight."""

from __future__ import annotations

import math
import os

from swarmphys.phases.coverage import CoveragePhase
from tests.floors.builders import corridor

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

RV = 2.0  # r_v of the corridor's robots
BEYOND = 1.05 * RV  # how far past the rest of the network the cut-off robot is put
# Way points every tenth of r_v: it comes into sight at the first one (BEYOND - 0.1 r_v < r_v) and
# stops there, some 0.95 r_v from its neighbour; a drive that skipped way points would end deeper.
STOPS_BEYOND = 0.85 * RV


def test_a_cut_off_robot_stops_as_soon_as_it_sees_the_network() -> None:
    """Catches a way back that leaves out its first way points: the robot must drive a tenth of
    r_v at a time and stop at the first that brings its neighbour into sight, not well inside."""
    phase = CoveragePhase(corridor(1.0, 30.0, 0.1, RV), incremental=True, live_coverage=False)
    phase.run(None, max_cycles=40)  # a few robots down the corridor
    ep = phase.episode
    slot = max((s for s in ep.robot_at if s not in ep.bases), key=lambda s: ep.slot_pos[s][0])
    rid = ep.robot_at[slot]
    others = [ep.world.position(r) for s, r in ep.robot_at.items() if s != slot]
    x = max(p[0] for p in others) + BEYOND
    ep.world.place(rid, (x, 0.5))
    ep.slot_pos[slot] = (x, 0.5)
    phase.perception.observe([slot])
    assert phase.deployment.rejoin({})
    gap = min(math.dist(ep.world.position(rid), p) for p in others)
    assert STOPS_BEYOND < gap < RV
