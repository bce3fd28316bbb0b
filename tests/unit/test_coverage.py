"""The coverage phase's loop and its result (phases/coverage.py) on floors small enough to run
in well under a second: what counts as progress, and what `connected` says of a lone base."""

from __future__ import annotations

import os

from swarmphys import run_coverage
from swarmphys.scenario.spec import CoverageParams, RobotSpec, Scenario, validate

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

STALL = 20  # the stall budget of the corridor run: fewer cycles than its placement-free stretch


def _box(w: float, h: float, base: tuple[float, float], robot: RobotSpec, **coverage: int) -> Scenario:
    """A validated w x h room with one base station."""
    return validate(
        Scenario(
            name="box",
            boundary=((0.0, 0.0), (w, 0.0), (w, h), (0.0, h)),
            base_stations=(base,),
            robot=robot,
            coverage=CoverageParams(**coverage),
        )
    )


def _longest_run_without_placement(cycles: tuple[tuple[int, int], ...]) -> int:
    """The most consecutive cycles in which no robot was placed."""
    longest = current = 0
    for _, placed in cycles:
        current = 0 if placed else current + 1
        longest = max(longest, current)
    return longest


def test_closing_fence_items_without_placing_a_robot_is_progress() -> None:
    """Catches a stall count that needs a placement AND a closed fence item to reset: closing
    the last fence items of a corridor places nobody for many cycles, yet is progress
    (the reason says "no robot placed, no fence item closed")."""
    # an 8 x 1 corridor, R = 0.1, r_v = 2: five robots in a row, then the far end's sides close
    r = run_coverage(_box(8.0, 1.0, (0.5, 0.5), RobotSpec(0.1, 2.0), stall_cycles=STALL))
    assert _longest_run_without_placement(r.cycles) > STALL  # the budget would cut a placement-only count
    assert r.metrics["complete"], r.metrics["incomplete_reason"]


def test_a_lone_base_station_is_still_linked_to_a_base() -> None:
    """Catches `connected` false for a network of one robot: every alive robot (the base station
    alone, no neighbour fits beside it) reaches a base station, so the network is not split."""
    # R = 0.45 in a 2 x 2 room, r_v = 1: a neighbour needs 4 R = 1.8 m of travel, more than r_v
    r = run_coverage(_box(2.0, 2.0, (1.0, 1.0), RobotSpec(0.45, 1.0)))
    assert r.metrics["robots"] == 1 and "no robot finds room" in r.metrics["incomplete_reason"]
    assert r.metrics["connected"] is True
