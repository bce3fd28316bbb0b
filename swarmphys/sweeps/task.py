"""One run of a sweep, as a worker executes it: scenario + swept values + seed in, one row out.

The function never raises: a run that fails (a combination the scenario refuses, an error inside
the run, the per-run time limit) is a row with its `error`. Nothing is written on the worker: the
state file and the GIF travel back as data and the driver writes them, so workers of an external
cluster need no shared folder.

The time limit is a deadline checked inside the run loop: `run_coverage` calls its progress
callback after every deployment cycle, and the callback raises once the deadline has passed.
Cycles are short (milliseconds, at most a push along the network), so a run stops within a cycle
of its limit and the worker process, its imports and its other work stay intact. Killing the
worker process instead would lose the imports and restart it (seconds), and a subprocess per run
would pay the interpreter start and the imports of numpy, pymunk and shapely (about a second) on
every run.
"""

from __future__ import annotations

import json
import os
import socket
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

# Imported here, not in run_spec: a worker loads them when it unpickles its first RunSpec, so
# the imports (half a second) never count against a run's time limit.
from swarmphys.api import run
from swarmphys.scenario.spec import Scenario
from swarmphys.state import state_dict
from swarmphys.sweeps.grid import Param, Value, apply_overrides

__all__ = ["RunOutput", "RunSpec", "RunTimeout", "row_of", "run_spec"]


class RunTimeout(Exception):
    """The run went past its time limit (raised inside the run loop, turned into an error row)."""


@dataclass(frozen=True)
class RunSpec:
    """What a worker needs for one run (pickled to it)."""

    scenario: Scenario
    overrides: tuple[tuple[Param, Value], ...]
    seed: int
    run_id: str
    timeout: float | None = None  # seconds, None for no limit
    video: bool = False  # also render a GIF of the run
    video_every: int | None = None  # physics steps per video frame; None: the video plan's choice


@dataclass(frozen=True)
class RunOutput:
    """A finished run: its row, and the state file (JSON text) and GIF bytes when there are any."""

    row: dict[str, Any]
    state_json: str | None = None
    gif: bytes | None = None


def row_of(metrics: dict[str, Any]) -> dict[str, Any]:
    """The table columns of a run's metrics: every key copied (optional metrics included), plus
    `bound`, the bound that `ratio` divides by (the area bound)."""
    row = {k: v for k, v in metrics.items() if k != "wall_time_s"}
    row["bound"] = metrics["bound_area"]
    return row


def _deadline(timeout: float | None, start: float) -> Callable[[], None]:
    def check() -> None:
        if timeout is not None and time.perf_counter() - start > timeout:
            raise RunTimeout(f"run time limit of {timeout:g} s exceeded")

    return check


def run_spec(spec: RunSpec) -> RunOutput:
    """Run one cell of the sweep and describe it as a row (never raises)."""
    start = time.perf_counter()
    row: dict[str, Any] = {p.name: v for p, v in spec.overrides}
    row.update(seed=spec.seed, run_id=spec.run_id, error="", worker=f"{socket.gethostname()}:{os.getpid()}")
    check = _deadline(spec.timeout, start)
    try:
        scn = apply_overrides(spec.scenario, [*spec.overrides, *_seed_override(spec)])

        def progress(_robots: int, _fence: int) -> None:
            check()

        result = run(scn, progress=progress)
        row.update(row_of(result.metrics))
        state = json.dumps(state_dict(result), indent=1) + "\n"
    except Exception as exc:  # every failure of a run is its row's error, the sweep goes on
        what = "timeout" if isinstance(exc, RunTimeout) else type(exc).__name__
        row["error"] = f"{what}: {exc}"
        row["wall_time_s"] = round(time.perf_counter() - start, 4)
        return RunOutput(row)
    row["wall_time_s"] = round(time.perf_counter() - start, 4)
    gif = None
    if spec.video:
        gif, row["video"] = _gif(scn, spec.video_every)
    return RunOutput(row, state, gif)


def _seed_override(spec: RunSpec) -> list[tuple[Param, Value]]:
    return [(Param("seed", "coverage", "seed", int), spec.seed)]


def _gif(scn: Scenario, every: int | None) -> tuple[bytes | None, str]:
    """The same run again (same seed, same run), recorded as a GIF in a private temporary folder;
    returns its bytes and the `video` column (filled in by the driver, or why there is no GIF).

    Rendering costs 10-50x the run itself, so it is a second pass outside the run's time and
    time limit; a failure to render costs the GIF, not the row."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    try:
        with tempfile.TemporaryDirectory(prefix="swarmphys-sweep-") as tmp:
            path = Path(tmp) / "run.gif"
            run(scn, video=path, every=every)
            return path.read_bytes(), ""
    except Exception as exc:  # the row stands without its GIF, and says why
        return None, f"not rendered: {type(exc).__name__}: {exc}"
