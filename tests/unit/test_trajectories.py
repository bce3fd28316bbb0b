"""Tests of swarmphys.trajectories: the rows the recorder keeps while a run goes."""

from __future__ import annotations

import numpy as np

from swarmphys.snapshot import DispatchView, Snapshot
from swarmphys.trajectories import TrajectoryRecorder


def _snap(step: int, dispatch: DispatchView | None = None) -> Snapshot:
    """One robot (id 7) at (1, 2), sampled at physics step `step`."""
    return Snapshot(
        time=step / 60.0,
        step=step,
        cycle=0,
        ids=np.array([7]),
        positions=np.array([[1.0, 2.0]]),
        angles=np.array([0.0]),
        alive=np.array([True]),
        base=np.array([True]),
        moving=np.array([False]),
        edges=np.zeros((0, 2), dtype=int),
        edge_kinds=np.zeros(0, dtype=int),
        just_placed=-1,
        radius=0.1,
        visibility=2.0,
        coverage=float("nan"),
        dispatch=dispatch,
    )


DISPATCH = DispatchView(event=(0.0, 0.0), lam=1.0, support=3.0, phase="detect")


def _steps_and_phases(rec: TrajectoryRecorder) -> list[tuple[int, str]]:
    return [(row[1], row[2]) for row in rec.robots]


def test_the_end_of_coverage_comes_after_the_last_coverage_sample() -> None:
    """Catches the end of coverage inserted at the wrong row (one before the last coverage
    sample, or at the top): coverage frames at steps 0 and 10, a dispatch frame at 20, and the
    end of coverage at step 15 that no frame caught: it goes between 10 and 20."""
    rec = TrajectoryRecorder()
    for s in (_snap(0), _snap(10), _snap(20, DISPATCH)):
        rec(s)
    rec.add_final(_snap(15), None)
    assert _steps_and_phases(rec) == [(0, "coverage"), (10, "coverage"), (15, "coverage"), (20, "dispatch")]


def test_the_end_of_coverage_a_frame_caught_is_not_repeated() -> None:
    """Catches the check for an end of coverage already sampled looking at the wrong row: the
    last coverage frame is at step 15, the end of coverage too, so no row is added."""
    rec = TrajectoryRecorder()
    for s in (_snap(0), _snap(15), _snap(20, DISPATCH)):
        rec(s)
    rec.add_final(_snap(15), _snap(20, DISPATCH))
    assert _steps_and_phases(rec) == [(0, "coverage"), (15, "coverage"), (20, "dispatch")]


def test_a_cycle_whose_computing_count_is_unknown_reads_minus_one() -> None:
    """Catches the placeholder of a cycle's computing robots being a plausible count (1) rather
    than -1 (not reported, as in the snapshots): two cycles, a count only for the first."""
    rec = TrajectoryRecorder()
    rec.cycle(1, 4)
    rec.cycle(2, 3)
    assert [row[3] for row in rec.cycles] == [-1, -1]  # none reported yet
    rec.add_computing([5])  # the metrics list one cycle only
    assert rec.cycles == [(1, 1, 4, 5), (2, 2, 3, -1)]
