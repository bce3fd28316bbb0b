"""Trajectories out: robot paths, the per-cycle series and the touch events of a run, as tables.

A :class:`TrajectoryRecorder` is a snapshot sink (like the video recorder, it only reads frozen
snapshots) that also takes the run's per-cycle figures and its touch events. Three tables come out:

- ``robots``: one row per robot per sample (time, step, phase, id, x, y, heading, alive, moving);
- ``cycles``: one row per deployment cycle (cycle, robots placed, open fence items, computing robots);
- ``touches``: one row per touch-sensor event (time, step, robot, sensor, kind, other).

:func:`write_trajectories` writes them as CSV (no extra needed) or Parquet (the ``sweep`` extra):
``FILE`` holds the robot samples, ``<stem>.cycles<ext>`` and ``<stem>.touches<ext>`` beside it.
"""

from __future__ import annotations

import csv
import functools
import io
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swarmphys.extras import require
from swarmphys.phases.results import CYCLE_COLUMNS, ROBOT_COLUMNS, TOUCH_COLUMNS, Trajectories
from swarmphys.snapshot import Snapshot
from swarmphys.state import write_atomic, write_atomic_with

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.world.physics import TouchEvent

__all__ = [
    "CYCLE_COLUMNS",
    "ROBOT_COLUMNS",
    "TOUCH_COLUMNS",
    "Trajectories",
    "TrajectoryRecorder",
    "companion_paths",
    "write_trajectories",
]

SUFFIXES = (".csv", ".parquet")


@dataclass
class TrajectoryRecorder:
    """Collects the rows while a run goes: call it with each snapshot and `cycle` after each
    deployment cycle; the touch events and computing counts come at the end (api.run wires it)."""

    robots: list[tuple[Any, ...]] = field(default_factory=list)
    cycles: list[tuple[Any, ...]] = field(default_factory=list)
    touches: list[tuple[Any, ...]] = field(default_factory=list)
    dt: float = 1.0 / 60.0  # the physics step, to give each touch event its step number

    def __call__(self, s: Snapshot) -> None:
        phase = "coverage" if s.dispatch is None else "dispatch"
        t, step = round(float(s.time), 6), int(s.step)
        for k in range(len(s.ids)):
            self.robots.append(
                (
                    t,
                    step,
                    phase,
                    int(s.ids[k]),
                    round(float(s.positions[k, 0]), 6),
                    round(float(s.positions[k, 1]), 6),
                    round(float(s.angles[k]), 6),
                    bool(s.alive[k]),
                    bool(s.moving[k]),
                )
            )

    def add_final(self, final: Snapshot | None, last: Snapshot | None) -> None:
        """The end of coverage (the state file's network) as a sample after the last coverage
        sample, and the end of the dispatch phase as the last sample, where frames missed them."""
        if final is not None:
            at = max((k for k, row in enumerate(self.robots) if row[2] == "coverage"), default=-1) + 1
            done = at > 0 and self.robots[at - 1][1] == int(final.step)
            if not done:
                tail = self.robots[at:]
                del self.robots[at:]
                self(final)
                self.robots.extend(tail)
        if last is not None and (not self.robots or self.robots[-1][1] != int(last.step)):
            self(last)

    def cycle(self, robots: int, fence_items: int) -> None:
        """One deployment cycle ended (the run's progress callback): its robots and open items;
        the robots that computed in it come at the end (`add_computing`)."""
        self.cycles.append((len(self.cycles) + 1, int(robots), int(fence_items), -1))

    def add_computing(self, per_cycle: list[int]) -> None:
        """The robots that took part in each cycle's computation (the metrics' computing_per_cycle,
        one entry per cycle in the same order as the progress calls)."""
        self.cycles = [
            (c, r, f, int(per_cycle[k]) if k < len(per_cycle) else -1)
            for k, (c, r, f, _) in enumerate(self.cycles)
        ]

    def touches_from(self, events: list[TouchEvent]) -> None:
        """Every touch event of the run (the world's touch log), in the order they fired."""
        self.touches.extend(
            (round(ev.time, 6), round(ev.time / self.dt), ev.robot, ev.sensor, ev.kind, ev.other)
            for ev in events
        )

    def result(self) -> Trajectories:
        return Trajectories(tuple(self.robots), tuple(self.cycles), tuple(self.touches))


def companion_paths(path: str | os.PathLike[str]) -> dict[str, Path]:
    """Where each table of a trajectories file goes: FILE, <stem>.cycles<ext>, <stem>.touches<ext>."""
    p = Path(path)
    return {
        "robots": p,
        "cycles": p.with_name(f"{p.stem}.cycles{p.suffix}"),
        "touches": p.with_name(f"{p.stem}.touches{p.suffix}"),
    }


def check_path(path: str | os.PathLike[str], what: str = "a Parquet trajectories file") -> str | None:
    """Why `path` cannot take trajectories (its suffix, its folder), or None when it can; a
    Parquet file where the sweep extra is missing raises MissingExtra (`what` names it), so
    that every caller refuses it before anything runs."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        return f"a trajectories file ends in .csv or .parquet, not {p.suffix or 'nothing'!r}"
    if not p.parent.is_dir():
        return f"no such folder: {p.parent}"
    if p.suffix.lower() == ".parquet":
        require("sweep", what)
    return None


def write_trajectories(traj: Trajectories, path: str | os.PathLike[str]) -> dict[str, Path]:
    """Write the three tables (CSV or Parquet by the suffix of `path`), each atomically."""
    why = check_path(path)
    if why is not None:
        raise ValueError(f"{path}: {why}")
    out = companion_paths(path)
    tables = {
        "robots": (ROBOT_COLUMNS, traj.robots),
        "cycles": (CYCLE_COLUMNS, traj.cycles),
        "touches": (TOUCH_COLUMNS, traj.touches),
    }
    if Path(path).suffix.lower() == ".csv":
        for name, (cols, rows) in tables.items():
            buf = io.StringIO()
            w = csv.writer(buf, lineterminator="\n")
            w.writerow(cols)
            w.writerows(rows)
            write_atomic(out[name], buf.getvalue())
        return out
    frames = traj.frames()
    for name, target in out.items():
        write_atomic_with(target, functools.partial(frames[name].to_parquet, index=False))
    return out
