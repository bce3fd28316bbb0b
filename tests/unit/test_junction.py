"""Relaxing the junction where two base stations' networks meet (phases/junction.py, 9.4)."""

from __future__ import annotations

import math

from swarmphys.algorithms.relax import relax_move, spread
from swarmphys.phases.coverage import CoveragePhase
from tests.floors.builders import room

Point = tuple[float, float]
R_V = 3.0
WIDTH, HEIGHT = 10.0, 8.0
# a robot put this far beyond a relax move's target, along the move, is out of sight of the
# mover where it stands (2.9 + the move's length > r_v) and in sight once it has moved
BEYOND = 2.9


def _junction() -> CoveragePhase:
    """A 10 x 8 room with base stations at its two ends, covered, the junction not yet relaxed."""
    sim = CoveragePhase(room(WIDTH, HEIGHT, ((1.0, 4.0), (9.0, 4.0)), visibility=R_V, name="two-bases"))
    assert sim.run() == (True, "")
    return sim


def _new_neighbours(sim: CoveragePhase) -> dict[int, Point]:
    """For each robot that has a relax move, a free place that its move brings into its sight."""
    ep, b = sim.episode, sim.planner.bearings
    out: dict[int, Point] = {}
    for s in sorted(ep.robot_at.keys() - ep.bases.keys()):
        move = relax_move(b, s)
        if move is None or spread(b, s) is None:
            continue
        p = ep.slot_pos[s]
        # the bearing-defined goal, as the controller realises it (7.2.2)
        a = ep.world.angle(ep.robot_at[s]) + move.bearing
        d = move.length * math.dist(p, ep.slot_pos[move.ref])
        e = (p[0] + (d + BEYOND) * math.cos(a), p[1] + (d + BEYOND) * math.sin(a))
        free = 0.3 < e[0] < WIDTH - 0.3 and 0.3 < e[1] < HEIGHT - 0.3
        if free and math.dist(e, p) > R_V and min(math.dist(e, q) for q in ep.slot_pos.values()) > 0.5:
            out[s] = e
    return out


def test_after_relaxing_the_planner_holds_the_links_the_robots_see() -> None:
    """Catches a relax move that refreshes only the neighbours its robot had both before and
    after it: a neighbour it gains (or loses) keeps its old view, and the planner's network no
    longer is the one the robots see."""
    sim = _junction()
    ep, planner = sim.episode, sim.planner
    extra: dict[int, int] = {}  # mover slot -> the slot of the robot put beyond its move
    for s, e in _new_neighbours(sim).items():
        extra[s] = planner.new_slot()
        ep.assign(extra[s], ep.spawn(e))
    sim.perception.observe(list(extra.values()))
    assert all(x not in planner.bearings[s] for s, x in extra.items())
    sim.junction.relax()
    assert all(set(planner.bearings[k]) == set(ep.view(k)) for k in ep.robot_at)
    assert any(x in planner.bearings[s] for s, x in extra.items())  # a move brought one in sight
