"""Where a sweep runs (sweeps/cluster.py): how many workers by default, how many task slots a
cluster has; no cluster is started, the machine and the client are stand-ins."""

from __future__ import annotations

import os

import pytest

from swarmphys.sweeps.cluster import default_workers, total_threads


class FakeClient:
    """A Dask client stand-in: only nthreads(), worker address -> threads."""

    def __init__(self, nthreads: dict[str, int]) -> None:
        self._nthreads = nthreads

    def nthreads(self) -> dict[str, int]:
        return self._nthreads


def test_default_workers_is_the_core_count_without_affinity(monkeypatch: pytest.MonkeyPatch) -> None:
    """Catches the fallback for systems without sched_getaffinity (macOS, Windows) capped at one
    worker or ignoring the core count: 4 cores give 4 workers."""
    monkeypatch.delattr(os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 4)
    assert default_workers() == 4


def test_default_workers_is_one_when_the_core_count_is_unknown(monkeypatch: pytest.MonkeyPatch) -> None:
    """Catches more than one worker guessed when os.cpu_count() cannot tell (returns None)."""
    monkeypatch.delattr(os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: None)
    assert default_workers() == 1


def test_total_threads_adds_up_the_workers() -> None:
    """Catches the task slots of a cluster miscounted: 3 + 2 threads are 5, one single-threaded
    worker is 1, and a cluster with no worker yet counts as 1 (runs wait, nothing divides by 0)."""
    assert total_threads(FakeClient({"tcp://a:1": 3, "tcp://b:1": 2})) == 5
    assert total_threads(FakeClient({"tcp://a:1": 1})) == 1
    assert total_threads(FakeClient({})) == 1
