"""A whole run, coverage then the events (phases/run.py's run_scenario)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from swarmphys.phases.episode import Hooks
from swarmphys.phases.results import STOPPED
from swarmphys.phases.run import run_scenario
from swarmphys.scenario.spec import EventSpec, validate
from tests.floors.builders import room

Point = tuple[float, float]
# the figures that differ between two runs of one scenario: wall-clock times
TIMES = ("wall_time_s", "planner_time_s", "sensing_time_s", "physics_time_s")


def _figures(metrics: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in metrics.items() if k not in TIMES}


def test_a_scenario_without_events_has_no_dispatch_phase() -> None:
    """Catches the dispatch phase starting on a scenario with no event: its result would carry
    a dispatch part (of no events) and the last frame of a phase that never was."""
    result = run_scenario(room())
    assert result.metrics["complete"]
    assert result.dispatch is None and result.last is None


def test_a_run_stopped_during_coverage_dispatches_no_event() -> None:
    """Catches the dispatch phase starting after the user stopped the run (q, Ctrl-C) in the
    coverage phase: the events wait for a run that goes on."""
    scn = room(events=(EventSpec((8.0, 6.0)),))
    result = run_scenario(scn, hooks=Hooks(stop=lambda: STOPPED))
    assert result.metrics["incomplete_reason"] == STOPPED
    assert result.dispatch is None


def test_a_stop_hook_with_its_own_reason_ends_the_run_before_any_event() -> None:
    """Catches a stop that only the two built-in reasons count: `stop=lambda: "time is up"`
    ended coverage, yet `stopped` was False and the event was dispatched all the same."""
    scn = room(events=(EventSpec((8.0, 6.0)),))
    result = run_scenario(scn, hooks=Hooks(stop=lambda: "time is up"))
    assert result.metrics["incomplete_reason"] == "time is up"
    assert result.stopped and result.stop_reason == "time is up"
    assert result.dispatch is None


def test_footprints_are_measured_only_on_request() -> None:
    """Catches footprints measured by default: they cost about a quarter of a run with several
    base stations, and a run that did not ask has no drive_gap_min / push_gap_min figures."""
    two = room(bases=((1.0, 4.0), (9.0, 4.0)))
    assert "drive_gap_min" not in run_scenario(two).metrics
    asked = run_scenario(two, footprints=True).metrics
    assert "drive_gap_min" in asked and "push_gap_min" in asked


def test_the_default_run_is_the_incremental_one() -> None:
    """Catches a run_scenario that by default recomputes the planner's whole state every cycle
    (the baseline the benchmarks compare against) instead of repairing it locally: its figures
    must be those of incremental=True (the baseline relabels every hop, hop_recomputes > 0)."""
    scn = room()
    assert _figures(run_scenario(scn).metrics) == _figures(run_scenario(scn, incremental=True).metrics)
    assert run_scenario(scn, incremental=False).metrics["hop_recomputes"] > 0


def test_the_free_area_is_written_to_four_decimals() -> None:
    """Catches the state file's free_area at another precision: a room 10 x 8 with a triangular
    pillar of area 1/3 (legs 1 and 2/3) has 80 - 1/3 = 79.666666... m^2 free, written 79.6667."""
    scn = room()
    pillar = ((2.0, 2.0), (3.0, 2.0), (2.0, 2.0 + 2.0 / 3.0))
    m = run_scenario(validate(replace(scn, obstacles=(pillar,)))).metrics
    assert m["free_area"] == 79.6667


def test_a_stop_during_the_dispatch_counts_as_a_stop() -> None:
    """Catches a `stopped` that looks only at coverage: a stop asked once the dispatch phase
    shows its first frame ends the run there, with dispatch.stopped set and `stopped` true,
    though coverage itself completed."""
    scn = room(events=(EventSpec((8.0, 6.0)),))
    dispatching: list[bool] = []

    def frame(s: Any) -> None:
        if s.dispatch is not None:
            dispatching.append(True)

    result = run_scenario(
        scn, on_snapshot=frame, every=1, hooks=Hooks(stop=lambda: STOPPED if dispatching else None)
    )
    assert result.metrics["complete"] and result.stop_reason is None
    assert result.dispatch is not None and result.dispatch["stopped"] == STOPPED
    assert result.stopped


def test_the_drive_shows_a_frame_every_so_many_physics_steps_to_its_end() -> None:
    """Catches driving frames that stop after the first few steps: a drive of T seconds shown
    every 4 physics steps of 1/30 s gives about 30 T / 4 frames captioned "driving", the last
    one near the drive's end."""
    scn = room(events=(EventSpec((8.0, 6.0)),))
    captions: list[str] = []
    result = run_scenario(scn, on_snapshot=lambda s: captions.append(s.caption), every=4)
    (e,) = result.dispatch["events"]
    driving = [c for c in captions if "driving" in c]
    expected = e["time_s"] * 30.0 / 4.0
    assert expected > 10  # a drive long enough to tell
    assert abs(len(driving) - expected) <= 2
