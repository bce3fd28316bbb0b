"""A run's verdict (phases/results.py) as README's exit-status table and docs/formats.md's `goal`
give it: ok when the fence is empty, at least 0.99 (the default --min-coverage) of the reachable
free space is covered, and every event was dispatched with every car at its target."""

from __future__ import annotations

from typing import Any

from swarmphys.phases.results import CoverageResult, goal_verdict
from swarmphys.scenario.spec import RobotSpec, Scenario

ROOM = Scenario("room", ((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)), ((1.0, 1.0),), RobotSpec(0.1, 2.5))
DOCUMENTED_DEFAULT = 0.99  # README: --min-coverage F ... (default 0.99)


def _metrics(covered: float = 1.0, reason: str = "") -> dict[str, Any]:
    """The metrics a run writes, as far as the verdict reads them."""
    return {
        "complete": not reason,
        "incomplete_reason": reason,
        "coverage_fraction": covered,
        "coverage_reachable": covered,
    }


def _result(metrics: dict[str, Any], dispatch: dict[str, Any] | None = None) -> CoverageResult:
    """A run's result on a small room with the default goal."""
    return CoverageResult(ROOM, (), (), metrics, seed=1, dispatch=dispatch)


def _event(status: str, reached: dict[str, bool]) -> dict[str, Any]:
    """An event's state-file entry, as far as the verdict reads it."""
    return {"status": status, "reached": reached}


def test_the_default_goal_is_99_percent_of_the_reachable_space() -> None:
    """Catches a default goal that moved from the documented 0.99 (one above 1 fails every run)."""
    assert _result(_metrics(covered=0.995)).ok
    assert _result(_metrics(covered=1.0)).min_coverage == DOCUMENTED_DEFAULT
    low = _result(_metrics(covered=0.985))
    assert not low.ok and "below the goal of 99 %" in low.why_not


def test_only_a_ctrl_c_counts_as_interrupted() -> None:
    """Catches an inverted interrupted flag: Ctrl-C in coverage or in dispatch is interrupted,
    a finished run, a budget end or the live window's q are not."""
    assert _result(_metrics(reason="interrupted")).interrupted
    assert _result(_metrics(), {"events": [], "stopped": "interrupted"}).interrupted
    assert not _result(_metrics()).interrupted
    assert not _result(_metrics(reason="cycle limit (70) reached")).interrupted
    assert not _result(_metrics(), {"events": [], "stopped": "stopped by the user"}).interrupted


def test_every_event_must_be_dispatched_with_every_car_at_its_target() -> None:
    """Catches an event test that passes the undispatched ones and fails the dispatched ones, or
    a count of cars short that counts the cars that got there or counts each car twice."""
    good = _event("dispatched", {"3": True, "4": True, "5": True})
    assert goal_verdict(_metrics(), {"events": [good, good]}, DOCUMENTED_DEFAULT) == (True, "")
    unsensed = _event("not sensed", {})
    assert goal_verdict(_metrics(), {"events": [good, unsensed]}, DOCUMENTED_DEFAULT) == (
        False,
        "event 2: not sensed",
    )
    # cars 3 and 5 got there, car 4 did not: one of three short
    one_short = _event("dispatched", {"3": True, "4": False, "5": True})
    assert goal_verdict(_metrics(), {"events": [good, one_short]}, DOCUMENTED_DEFAULT) == (
        False,
        "event 2: 1 of 3 cars short of their targets",
    )
