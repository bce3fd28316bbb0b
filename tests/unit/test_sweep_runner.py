"""The sweep's driver loop (sweeps/runner.py): what the progress bar is told as results come in,
with a stand-in Dask client whose runs are already finished (no cluster is started)."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

import distributed
import pytest

import swarmphys.sweeps.runner as runner
from swarmphys import load_scenario
from swarmphys.sweeps.task import RunOutput, RunSpec

SCN = load_scenario("rect-25x20")


class FakeFuture:
    """A finished task: its output is a row with the run's id (and an error for run "r2")."""

    def __init__(self, spec: RunSpec) -> None:
        self.spec = spec

    def result(self) -> RunOutput:
        return RunOutput({"run_id": self.spec.run_id, "error": "boom" if self.spec.run_id == "r2" else ""})

    def release(self) -> None:
        pass


class FakeClient:
    """A client of a cluster of `threads` single-threaded workers."""

    def __init__(self, threads: int) -> None:
        self.threads = threads

    def submit(self, fn: Any, spec: RunSpec, **kwargs: Any) -> FakeFuture:
        return FakeFuture(spec)

    def nthreads(self) -> dict[str, int]:
        return {f"tcp://w{k}:1": 1 for k in range(self.threads)}


class RecordingBar:
    """The progress bar stand-in: what each update said (failed so far, running now)."""

    def __init__(self) -> None:
        self.updates: list[tuple[bool, int]] = []
        self.bar = self  # _Bar's tqdm, for bar.bar.write

    def write(self, text: str) -> None:
        pass

    def update(self, failed: bool, running: int) -> None:
        self.updates.append((failed, running))


def in_order(futures: Iterable[FakeFuture]) -> Iterator[FakeFuture]:
    yield from list(futures)


def test_the_bar_counts_as_running_no_more_than_the_workers_nor_the_runs_left(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Catches the runs shown as running capped the wrong way: 6 runs on 2 workers are 2 running
    while 2 or more are left, then 1, then 0 (never 5 on 2 workers, never 2 with 1 left)."""
    monkeypatch.setattr(distributed, "as_completed", in_order)
    specs = [RunSpec(SCN, (), k, f"r{k}") for k in range(1, 7)]
    done: list[str] = []
    bar = RecordingBar()
    runner._run_on(FakeClient(threads=2), specs, lambda out: done.append(out.row["run_id"]), bar)  # type: ignore[arg-type]
    assert done == ["r1", "r2", "r3", "r4", "r5", "r6"]
    # after the k-th result 6 - k runs are left: min(2 workers, 6 - k) of them running
    assert [running for _, running in bar.updates] == [2, 2, 2, 2, 1, 0]
    assert [failed for failed, _ in bar.updates] == [False, True, False, False, False, False]
