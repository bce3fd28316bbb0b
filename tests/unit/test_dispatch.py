"""The dispatch phase (phases/dispatch.py) on a small room: what the state file says of a drive
that the time limit cuts short."""

from __future__ import annotations

import os

import pytest

from swarmphys import run_coverage
from swarmphys.scenario.spec import DispatchParams, EventSpec, RobotSpec, Scenario, validate

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

LIMIT_S = 1.0  # simulated seconds the dispatch may take: too short for any car to get there


def test_a_drive_cut_by_the_time_limit_took_the_time_limit() -> None:
    """Catches a dispatch time measured on the world's clock (coverage's time added) rather
    than from the start of the drive, for the cars still driving when the limit ends it."""
    scn = Scenario(
        "room",
        ((0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)),
        ((1.0, 1.0),),
        RobotSpec(0.2, 2.0),
        events=(EventSpec((3.5, 3.5), lam=1.0),),
        dispatch=DispatchParams(time_limit=LIMIT_S),
    )
    (e,) = run_coverage(validate(scn)).dispatch["events"]
    assert e["started_s"] > 10.0 * LIMIT_S  # coverage took a while: the two clocks differ
    assert e["reached"] and not any(e["reached"].values())
    assert all(why.endswith("time limit") for why in e["unreached"].values())
    assert e["time_s"] == pytest.approx(LIMIT_S, abs=1e-6)
