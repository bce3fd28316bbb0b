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
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from swarmphys.phases.episode import Hooks
from swarmphys.phases.results import DEFAULT_MIN_COVERAGE, CoverageResult
from swarmphys.phases.run import run_scenario
from swarmphys.render.plan import (
    DEFAULT_DURATION,
    FAST_FORWARD,
    FramePlan,
    clock_speedup,
    fit_size,
    frame_plan,
    hold_frames,
    idle_ranges,
)
from swarmphys.scenario import Scenario
from swarmphys.scenario.maps.source import load_any
from swarmphys.snapshot import Snapshot
from swarmphys.state import unwritable, write_state
from swarmphys.trajectories import TrajectoryRecorder, check_path, write_trajectories
from swarmphys.world.physics import DT, TouchEvent

__all__ = [
    "count_steps",
    "plan_frames",
    "render_png",
    "render_rgb",
    "render_voronoi_png",
    "run",
    "voronoi_png_path",
]


def count_steps(
    scn: Scenario, *, incremental: bool = True, progress: Callable[[int, int], None] | None = None
) -> tuple[int, ...]:
    """Physics steps of each phase of a run, from a headless run (a run is a pure function of
    scenario and seed, and much cheaper without frames): coverage, then each drive of the
    dispatch phase (its frames count from 0 again; it lasts ``time_s`` of simulated time)."""
    return _phase_steps(run_scenario(scn, incremental=incremental, progress=progress))


def _phase_steps(result: CoverageResult) -> tuple[int, ...]:
    drives = [round(e["time_s"] / DT) for e in (result.dispatch or {}).get("events", [])]
    return (int(result.metrics["physics_steps"]), *drives)


def plan_frames(
    scn: Scenario,
    *,
    fps: float = 30.0,
    duration: float = DEFAULT_DURATION,
    incremental: bool = True,
    progress: Callable[[int, int], None] | None = None,
    fast: int = FAST_FORWARD,
) -> FramePlan:
    """The stride that gives about ``duration`` seconds of frames at ``fps``, from the physics
    steps that a headless pass counts (the rendered run then takes exactly as many); each event
    adds one still (its outcome). Cycles that placed no robot pass ``fast`` times faster."""
    result = run_scenario(scn, incremental=incremental, progress=progress)
    return frame_plan(
        _phase_steps(result),
        fps=fps,
        duration=duration,
        stills=len(scn.events),
        idle=idle_ranges(result.cycles),
        fast=fast,
    )


VIDEO_SUFFIXES = (".mp4", ".gif")


def _check_outputs(**paths: str | os.PathLike[str] | None) -> None:
    """Refuse, before anything runs, an output the run could not write (as the CLI does)."""
    for kind, path in paths.items():
        if path is None:
            continue
        why = unwritable(path)
        if kind == "video" and Path(path).suffix.lower() not in VIDEO_SUFFIXES:
            why = f"{path}: unsupported video extension {Path(path).suffix!r} (use .mp4 or .gif)"
        if kind == "trajectories":
            why = why or check_path(path)
        if why is not None:
            raise ValueError(f"{kind}: {why}")


def run(
    scenario: str | os.PathLike[str] | Scenario,
    *,
    video: str | os.PathLike[str] | None = None,
    png: str | os.PathLike[str] | None = None,
    state: str | os.PathLike[str] | None = None,
    trajectories: str | os.PathLike[str] | bool | None = None,
    every: int | None = None,
    plan: FramePlan | None = None,
    fps: float = 30.0,
    duration: float = DEFAULT_DURATION,
    size: tuple[int, int] | None = None,
    progress: Callable[[int, int], None] | None = None,
    on_snapshot: Callable[[Snapshot], None] | None = None,
    incremental: bool = True,
    min_coverage: float = DEFAULT_MIN_COVERAGE,
    stop: Callable[[], str | None] | None = None,
    **overrides: Any,
) -> CoverageResult:
    """Run coverage of a scenario (path, bundled name, ROS map .yaml or Scenario) with overrides
    such as seed=, radius=, visibility=, rules=, max_robots=, events=[EventSpec, ...] (replaces the
    file's), dispatch={"law": "rough", ...}; then the dispatch phase when there are events.
    Optionally write a video (.mp4/.gif, with a PNG of the last frame and
    `<video name>-voronoi.png`, the Voronoi partition of the covered network, beside it), a PNG
    alone, the state file, and the trajectories (a .csv or .parquet path; True keeps them in
    ``result.trajectories`` without writing). Outputs that could not be written are refused
    (ValueError) before anything runs.

    Frames (video, trajectories or ``on_snapshot``) come every ``every`` physics steps; by default
    every so many that the video lasts about ``duration`` seconds at ``fps`` (:func:`plan_frames`),
    the final frame held two seconds more. ``size`` is the box the frame fits in, at the floor's
    aspect ratio. ``result.ok`` says whether the run reached its goal (fence empty, at least
    ``min_coverage`` of the reachable free space covered, every car at its target); ``plan``
    (from :func:`plan_frames`) spares the headless pass when the caller made one; ``stop`` is
    asked every physics step for a reason to end the run now (Ctrl-C in the CLI).
    """
    traj_path = trajectories if isinstance(trajectories, str | os.PathLike) else None
    _check_outputs(video=video, png=png, state=state, trajectories=traj_path)
    scn = load_any(scenario, **overrides)
    if (
        plan is None
        and every is None
        and (video is not None or on_snapshot is not None or bool(trajectories))
    ):
        plan = plan_frames(scn, fps=fps, duration=duration, incremental=incremental)
    every = every if every is not None else plan.stride if plan is not None else 4
    recorder = TrajectoryRecorder(dt=DT) if trajectories else None
    touches: list[TouchEvent] | None = [] if recorder is not None else None
    sinks = [f for f in (recorder, on_snapshot) if f is not None]
    keep_frames = video is not None and not sinks  # only the video wants frames: build no others
    if recorder is not None:
        progress = _counting(progress, recorder)

    def go(extra: Callable[[Snapshot], None] | None = None) -> CoverageResult:
        # the recorders first: a frame on which the user's sink stops the run is still recorded
        fan = [extra, *sinks] if extra is not None else sinks
        return run_scenario(
            scn,
            on_snapshot=_fan_out(fan),
            every=every,
            progress=progress,
            incremental=incremental,
            hooks=Hooks(stop, touches, plan.keeps if keep_frames and plan is not None else None),
        )

    if video is None:
        result = go()
    else:
        result = _record_video(scn, go, video, fps, fit_size(scn, size), plan, every)
        png = png or Path(video).with_suffix(".png")
    result = replace(result, min_coverage=min_coverage)
    if recorder is not None:
        recorder.add_final(result.final, result.last)
        recorder.add_computing(result.metrics.get("computing_per_cycle", []))
        recorder.touches_from(touches or [])
        result = replace(result, trajectories=recorder.result())
    _write_outputs(result, png, state, traj_path, size)
    return result


def _record_video(
    scn: Scenario,
    go: Callable[[Callable[[Snapshot], None]], CoverageResult],
    video: str | os.PathLike[str],
    fps: float,
    frame_size: tuple[int, int],
    plan: FramePlan | None,
    every: int,
) -> CoverageResult:
    """The run with a video recorder among its sinks (its idle cycles hurried by the plan), the
    final frame held, and the Voronoi picture beside the video."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from swarmphys.render import Recorder

    speedup = clock_speedup(every, fps)
    with Recorder(scn, video, fps=fps, size=frame_size, speedup=speedup, plan=plan) as rec:
        result = go(rec)
        rec.finish(result.last or result.final, hold=hold_frames(fps))
    if result.final is not None:
        render_voronoi_png(scn, result.final, voronoi_png_path(video), size=frame_size)
    return result


def _write_outputs(
    result: CoverageResult,
    png: str | os.PathLike[str] | None,
    state: str | os.PathLike[str] | None,
    trajectories: str | os.PathLike[str] | None,
    size: tuple[int, int] | None,
) -> None:
    """The PNG of the last frame, the state file and the trajectories, each written atomically."""
    last = result.last or result.final  # the end of the dispatch phase when events ran
    if png is not None and last is not None:
        render_png(result.scenario, last, png, size=fit_size(result.scenario, size))
    if state is not None:
        write_state(result, state)
    if trajectories is not None and result.trajectories is not None:
        write_trajectories(result.trajectories, trajectories)


def _fan_out(sinks: list[Callable[[Snapshot], None]]) -> Callable[[Snapshot], None] | None:
    """One snapshot sink that hands each frame to every one of `sinks` (None for none)."""
    if not sinks:
        return None
    if len(sinks) == 1:
        return sinks[0]

    def fan(s: Snapshot) -> None:
        for f in sinks:
            f(s)

    return fan


def _counting(
    progress: Callable[[int, int], None] | None, recorder: TrajectoryRecorder
) -> Callable[[int, int], None]:
    """The progress callback that also records each cycle's robots and fence items."""

    def update(robots: int, fence: int) -> None:
        recorder.cycle(robots, fence)
        if progress is not None:
            progress(robots, fence)

    return update


def render_rgb(scn: Scenario, snapshot: Snapshot, size: tuple[int, int] = (960, 720)) -> np.ndarray:
    """One frame as an (H, W, 3) uint8 array, for notebooks (matplotlib's imshow, PIL)."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from swarmphys.render.draw import FrameRenderer
    from swarmphys.render.video import rgb_array

    return rgb_array(FrameRenderer(scn, size).render(snapshot))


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
