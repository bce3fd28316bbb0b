"""The Python API for notebooks and scripts; the CLI is a thin layer over it.

>>> import swarmphys
>>> result = swarmphys.run("rect-25x20", seed=3, visibility=4.0, video="room.mp4")
>>> result.metrics["coverage_fraction"], result.complete

A video lasts about ``duration`` seconds (60) whatever the floor: a headless pass counts the
physics steps first (:func:`plan_frames`), then the run is rendered with the stride that fits.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from swarmphys.phases.results import CoverageResult
from swarmphys.phases.run import run_scenario
from swarmphys.render.plan import (
    DEFAULT_DURATION,
    FramePlan,
    clock_speedup,
    fit_size,
    frame_plan,
    hold_frames,
)
from swarmphys.scenario import Scenario, load_scenario
from swarmphys.snapshot import Snapshot
from swarmphys.world.physics import DT

__all__ = ["count_steps", "plan_frames", "render_png", "render_voronoi_png", "run", "voronoi_png_path"]


def count_steps(
    scn: Scenario, *, incremental: bool = True, progress: Callable[[int, int], None] | None = None
) -> tuple[int, ...]:
    """Physics steps of each phase of a run, from a headless run (a run is a pure function of
    scenario and seed, and much cheaper without frames): coverage, then each drive of the
    dispatch phase (its frames count from 0 again; it lasts ``time_s`` of simulated time)."""
    result = run_scenario(scn, incremental=incremental, progress=progress)
    drives = [round(e["time_s"] / DT) for e in (result.dispatch or {}).get("events", [])]
    return (int(result.metrics["physics_steps"]), *drives)


def plan_frames(
    scn: Scenario,
    *,
    fps: float = 30.0,
    duration: float = DEFAULT_DURATION,
    incremental: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> FramePlan:
    """The stride that gives about ``duration`` seconds of frames at ``fps``, from the physics
    steps that a headless pass counts (the rendered run then takes exactly as many); each event
    adds one still (its outcome)."""
    steps = count_steps(scn, incremental=incremental, progress=progress)
    return frame_plan(steps, fps=fps, duration=duration, stills=len(scn.events))


def run(
    scenario: str | os.PathLike[str] | Scenario,
    *,
    video: str | os.PathLike[str] | None = None,
    png: str | os.PathLike[str] | None = None,
    state: str | os.PathLike[str] | None = None,
    every: int | None = None,
    fps: float = 30.0,
    duration: float = DEFAULT_DURATION,
    size: tuple[int, int] | None = None,
    progress: Callable[[int, int], None] | None = None,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    incremental: bool = True,
    **overrides: Any,
) -> CoverageResult:
    """Run coverage of a scenario (path, bundled name or Scenario) with overrides such as
    seed=, radius=, visibility=, rules=, max_robots=, events=[EventSpec, ...] (replaces the
    file's), dispatch={"law": "rough", ...}; then the dispatch phase when there are events.
    Optionally write a video (.mp4/.gif, with a PNG of the last frame and
    `<video name>-voronoi.png`, the Voronoi partition of the covered network, beside it), a PNG alone,
    and the state file.

    Frames (video or ``on_snapshot``) come every ``every`` physics steps; by default every
    so many that the video lasts about ``duration`` seconds at ``fps`` (:func:`plan_frames`),
    the final frame held two seconds more. ``size`` is the box the frame fits in, at the
    floor's aspect ratio (default: a size at which a robot is a few pixels across).
    """
    scn = (
        scenario.with_overrides(**overrides)
        if isinstance(scenario, Scenario)
        else load_scenario(scenario, **overrides)
    )
    if every is None:
        wanted = video is not None or on_snapshot is not None
        every = plan_frames(scn, fps=fps, duration=duration, incremental=incremental).stride if wanted else 4
    frame_size: tuple[int, int] | None = None
    if video is not None or png is not None:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        frame_size = fit_size(scn, size)
    if video is None:
        result = run_scenario(
            scn, on_snapshot=on_snapshot, every=every, progress=progress, incremental=incremental
        )
    else:
        from swarmphys.render import Recorder

        assert frame_size is not None  # computed above for every video
        with Recorder(scn, video, fps=fps, size=frame_size, speedup=clock_speedup(every, fps)) as rec:

            def sink(s: Snapshot) -> None:
                rec(s)
                if on_snapshot is not None:
                    on_snapshot(s)

            result = run_scenario(
                scn, on_snapshot=sink, every=every, progress=progress, incremental=incremental
            )
            rec.finish(result.last or result.final, hold=hold_frames(fps))
        png = png or Path(video).with_suffix(".png")
        if result.final is not None:
            render_voronoi_png(scn, result.final, voronoi_png_path(video), size=frame_size)
    last = result.last or result.final  # the end of the dispatch phase when events ran
    if png is not None and last is not None:
        assert frame_size is not None
        render_png(scn, last, png, size=frame_size)
    if state is not None:
        from swarmphys.state import write_state

        write_state(result, state)
    return result


def render_png(
    scn: Scenario, snapshot: Snapshot, path: str | os.PathLike[str], size: tuple[int, int] = (960, 720)
) -> Path:
    """A PNG of one frame (any snapshot a run handed to on_snapshot, or result.final)."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from swarmphys.render import render_png as _render_png

    return _render_png(scn, snapshot, path, size=size)


def voronoi_png_path(video: str | os.PathLike[str]) -> Path:
    """Where the Voronoi picture of a run goes: `<video name>-voronoi.png` beside the video."""
    v = Path(video)
    return v.with_name(f"{v.stem}-voronoi.png")


def render_voronoi_png(
    scn: Scenario, snapshot: Snapshot, path: str | os.PathLike[str], size: tuple[int, int] = (960, 720)
) -> Path:
    """A PNG of the Voronoi partition (clipped to free space) of the alive robots of a snapshot."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from swarmphys.analysis.voronoi import voronoi_cells
    from swarmphys.render.voronoi_png import render_voronoi_png as _render

    alive = snapshot.positions[snapshot.alive.astype(bool)]
    return _render(scn, snapshot, voronoi_cells(scn, alive), path, size=size)
