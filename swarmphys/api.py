"""The Python API for notebooks and scripts; the CLI is a thin layer over it.

>>> import swarmphys
>>> result = swarmphys.run("rect-25x20", seed=3, visibility=4.0, video="room.mp4")
>>> result.metrics["coverage_fraction"], result.complete
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .scenario import Scenario, load_scenario
from .simulation import CoverageResult, run_coverage
from .snapshot import Snapshot

__all__ = ["render_png", "run"]


def run(
    scenario: str | os.PathLike[str] | Scenario,
    *,
    video: str | os.PathLike[str] | None = None,
    png: str | os.PathLike[str] | None = None,
    state: str | os.PathLike[str] | None = None,
    every: int = 4,
    fps: float = 30.0,
    progress: Callable[[int, int], None] | None = None,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    incremental: bool = True,
    **overrides: Any,
) -> CoverageResult:
    """Run coverage of a scenario (path, bundled name or Scenario) with overrides such as
    seed=, radius=, visibility=, rules=, max_robots=, events=[EventSpec, ...] (replaces the
    file's), dispatch={"law": "rough", ...}; then the dispatch phase when there are events.
    Optionally write a video (.mp4/.gif, with a PNG of the last frame beside it), a PNG alone,
    and the state file."""
    scn = (
        scenario.with_overrides(**overrides)
        if isinstance(scenario, Scenario)
        else load_scenario(scenario, **overrides)
    )
    if video is None:
        result = run_coverage(
            scn, on_snapshot=on_snapshot, every=every, progress=progress, incremental=incremental
        )
    else:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        from .render import Recorder

        with Recorder(scn, video, fps=fps) as rec:

            def sink(s: Snapshot) -> None:
                rec(s)
                if on_snapshot is not None:
                    on_snapshot(s)

            result = run_coverage(
                scn, on_snapshot=sink, every=every, progress=progress, incremental=incremental
            )
            rec.finish(result.last or result.final, hold=int(fps))
        png = png or Path(video).with_suffix(".png")
    last = result.last or result.final  # the end of the dispatch phase when events ran
    if png is not None and last is not None:
        render_png(scn, last, png)
    if state is not None:
        from .state import write_state

        write_state(result, state)
    return result


def render_png(
    scn: Scenario, snapshot: Snapshot, path: str | os.PathLike[str], size: tuple[int, int] = (960, 720)
) -> Path:
    """A PNG of one frame (any snapshot a run handed to on_snapshot, or result.final)."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from .render import render_png as _render_png

    return _render_png(scn, snapshot, path, size=size)
