"""One run of a sweep as a worker runs it (sweeps/task.py): its wall time and its time limit,
on a small room, with the task's clock replaced by one the test sets."""

from __future__ import annotations

from pathlib import Path

import pytest

import swarmphys.sweeps.task as task
from swarmphys import load_scenario
from swarmphys.scenario.spec import Scenario
from swarmphys.sweeps.task import RunSpec, run_spec

SMALL = """name = "small"
boundary = [[0, 0], [3, 0], [3, 2], [0, 2]]
base_stations = [[1.5, 1.0]]
[robot]
radius = 0.1
visibility = 3.0
"""
START = 1000.0  # s, the clock when the run starts


class FakeClock:
    """The task module's `time`: perf_counter() is START on the first call, `later` after."""

    def __init__(self, later: float) -> None:
        self.later = later
        self.calls = 0

    def perf_counter(self) -> float:
        self.calls += 1
        return START if self.calls == 1 else self.later


def small_room(tmp: Path) -> Scenario:
    path = tmp / "small.toml"
    path.write_text(SMALL)
    return load_scenario(path)


def test_the_wall_time_is_the_time_since_the_start_to_a_tenth_of_a_millisecond(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Catches the wall time added to the start instead of measured from it, or kept to more
    digits than the table's 0.1 ms: 1.234567 s after the start is 1.2346 s."""
    monkeypatch.setattr(task, "time", FakeClock(START + 1.234567))
    out = run_spec(RunSpec(small_room(tmp_path), (), 1, "s1"))
    assert out.row["error"] == ""
    assert out.row["wall_time_s"] == 1.2346


def test_a_run_at_its_time_limit_is_not_over_yet(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Catches the deadline reached counted as passed: the limit stops a run once it is past
    its time limit, so a run whose clock shows exactly 2 s of a 2 s limit goes on."""
    monkeypatch.setattr(task, "time", FakeClock(START + 2.0))  # 1002.0 - 1000.0 is exactly 2.0
    out = run_spec(RunSpec(small_room(tmp_path), (), 1, "s1", timeout=2.0))
    assert out.row["error"] == "" and out.row["wall_time_s"] == 2.0


def test_a_run_past_its_time_limit_is_a_timeout_row(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Catches the time limit never enforced: a clock past the limit ends the run as an error row."""
    monkeypatch.setattr(task, "time", FakeClock(START + 2.5))
    out = run_spec(RunSpec(small_room(tmp_path), (), 1, "s1", timeout=2.0))
    assert out.row["error"] == "timeout: run time limit of 2 s exceeded"
    assert out.row["wall_time_s"] == 2.5 and out.state_json is None
