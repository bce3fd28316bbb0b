"""The coverage fraction the video captions show while a run goes on (phases/live.py)."""

from __future__ import annotations

import math

import pytest

from swarmphys.phases.coverage import CoveragePhase
from swarmphys.phases.live import LiveCoverage
from swarmphys.scenario.spec import Scenario
from tests.floors.builders import room

# A 10 x 8 room, one base station in the middle, r_v = 3: the base robot's disc of vision lies
# wholly inside the room (3 m from the wall at most 4 m away), so alone it sees
# pi * 3^2 / (10 * 8) = 0.3534 of the floor.
VISIBILITY = 3.0
BASE_ONLY = math.pi * VISIBILITY**2 / (10.0 * 8.0)
# The caption samples the floor on a grid of cells a fraction of r_v wide: a disc's sampled
# area is off by at most a few per cent.
GRID_SLACK = 0.02


def _room() -> Scenario:
    return room(visibility=VISIBILITY, p_rim=0.0)


def _interior_slot(phase: CoveragePhase) -> int:
    """A slot (not a base) whose robot's disc of vision reaches no wall of the room."""
    ep = phase.episode
    return max(
        (s for s in ep.robot_at if s not in ep.bases),
        key=lambda s: min(
            ep.slot_pos[s][0], 10 - ep.slot_pos[s][0], ep.slot_pos[s][1], 8 - ep.slot_pos[s][1]
        ),
    )


def test_the_caption_shows_the_base_robots_disc_of_vision_at_the_start() -> None:
    """Catches a caption grid far too coarse (cells r_v * 8 wide instead of r_v / 8): the
    fraction of one robot's disc in the room would come out 0 or 1."""
    phase = CoveragePhase(_room(), live_coverage=True)
    assert phase.episode.snapshot().coverage == pytest.approx(BASE_ONLY, abs=GRID_SLACK)


def test_after_failures_the_caption_shows_the_survivors_fraction_afresh() -> None:
    """Catches a retrack that keeps the dead robots' discs (the tracker only adds) or that
    measures on another grid than the tracking from scratch: once every robot but the base
    robot has failed, the caption shows the base robot's disc, as tracking it alone does."""
    phase = CoveragePhase(_room(), live_coverage=True)
    assert phase.run() == (True, "")
    ep = phase.episode
    for s in sorted(ep.robot_at.keys() - ep.bases.keys()):
        phase.failures.fail(s)
    shown = ep.snapshot().coverage
    assert shown == pytest.approx(BASE_ONLY, abs=GRID_SLACK)
    LiveCoverage(ep, enabled=True).track(list(ep.robot_at))
    assert shown == ep.snapshot().coverage  # (tracking afresh shows its fraction on the frames)


def test_without_live_coverage_a_failure_shows_no_fraction() -> None:
    """Catches a retrack of a switched-off tracker that builds one: a headless run, which never
    asked for the caption's fraction, would measure it after every failure or removal."""
    phase = CoveragePhase(_room())
    assert phase.run() == (True, "")
    phase.failures.fail(_interior_slot(phase))
    assert math.isnan(phase.episode.snapshot().coverage)
