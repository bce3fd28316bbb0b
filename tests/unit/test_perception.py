"""The time a coverage run spends perceiving, planning and in physics (phases/perception.py's
Timers, reported in the state file)."""

from __future__ import annotations

from swarmphys.phases.run import run_scenario
from tests.floors.builders import room

# wall_time_s is rounded to 1 ms, the three parts to 0.1 ms
ROUNDING = 0.001
PARTS = ("planner_time_s", "sensing_time_s", "physics_time_s")


def test_no_part_of_a_runs_time_is_negative_or_longer_than_the_run() -> None:
    """Catches a timer that does not start at 0 s, that subtracts the time it measures, or that
    adds a clock reading instead of a difference of two: each part of the state file's time split
    must lie between 0 and the run's wall-clock time."""
    scn = room()
    m = run_scenario(scn, max_cycles=4).metrics  # a few cycles: a run of some hundredths of a second
    assert m["placement_rounds"] > 0  # robots were placed: every part had work to time
    for part in PARTS:
        assert 0.0 <= m[part] <= m["wall_time_s"] + ROUNDING, part
