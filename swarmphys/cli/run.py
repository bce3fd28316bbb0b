"""`swarmphys run [SCENARIO]`: coverage (and the dispatch of the scenario's events) on a scenario
file, a bundled name or a ROS map, written as a video and a state file, or shown in a window.

Exit status: 0 the run reached its goal (fence empty, at least --min-coverage of the reachable
free space covered, every event dispatched with every car at its target), 1 it did not (the
summary and the state file say why), 2 bad input (refused before anything runs), 130 Ctrl-C
(the state and the video so far are written whole; a second Ctrl-C exits at once).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Callable
from pathlib import Path

from tqdm import tqdm

from swarmphys.api import plan_frames, run
from swarmphys.cli.coverage_options import add_coverage_options, coverage_overrides
from swarmphys.cli.interrupt import CtrlC
from swarmphys.cli.options import (
    MAP_ONLY_OPTIONS,
    add_map_options,
    check_display,
    frame_size,
    map_options,
    writable,
)
from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.cli.summary import summary_line
from swarmphys.phases.results import DEFAULT_MIN_COVERAGE
from swarmphys.render.draw import speed_label
from swarmphys.render.plan import FramePlan, fit_size
from swarmphys.render.viewer import Viewer
from swarmphys.scenario import (
    DEFAULT_SCENARIO,
    LAWS,
    EventSpec,
    Scenario,
    ScenarioError,
    load_scenario,
)
from swarmphys.scenario.maps import is_map_file, load_map
from swarmphys.trajectories import check_path

__all__ = ["RUN", "VIDEO_EXTS"]

VIDEO_EXTS = (".mp4", ".gif")


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"a scenario .toml file, a bundled name or a ROS map .yaml (default: {DEFAULT_SCENARIO})",
    )
    p.add_argument("--out", help="video file, .mp4 or .gif (default: <scenario name>.mp4)")
    p.add_argument("--state", help="write the state file (JSON) here")
    p.add_argument(
        "--trajectories",
        help="write robot paths (one row per robot per frame), the per-cycle series and the touch "
        "events here: FILE.csv or FILE.parquet, with FILE.cycles.* and FILE.touches.* beside it",
    )
    p.add_argument(
        "--min-coverage",
        type=float,
        default=DEFAULT_MIN_COVERAGE,
        help="the goal: exit 0 only when at least this fraction of the reachable free space is "
        f"covered (default {DEFAULT_MIN_COVERAGE})",
    )
    p.add_argument("--radius", type=float, help="robot radius R")
    p.add_argument("--visibility", type=float, help="visibility r_v")
    add_coverage_options(p)
    p.add_argument(
        "--event",
        action="append",
        default=[],
        metavar="X,Y[,LAMBDA]",
        help="an event after coverage at (X, Y) with amplitude LAMBDA (default 1); repeatable, "
        "added after the scenario's [[events]]",
    )
    p.add_argument("--law", choices=LAWS, help="the cars' control law (overrides [dispatch] law)")
    _video_arguments(p)
    add_map_options(p)


def _video_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--every",
        type=int,
        help="a frame every K physics steps (default: as many as make the video last --duration seconds)",
    )
    p.add_argument(
        "--duration", type=float, default=60.0, help="seconds of video for the run, then 2 s of its end (60)"
    )
    p.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
    p.add_argument(
        "--size", type=frame_size, help="the box the frame fits in, WxH (default: a robot is a few pixels)"
    )
    p.add_argument("--view", action="store_true", help="show the run live in a window (keys: README)")
    p.add_argument("--no-video", action="store_true", help="write no video (and no PNG)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")


def _progress(
    quiet: bool, desc: str = "coverage"
) -> tuple[Callable[[int, int], None] | None, Callable[[], None]]:
    """A progress bar on stderr (robots and fence size a cycle), and the call that closes it."""
    if quiet:
        return None, lambda: None
    bar = tqdm(desc=desc, unit=" cycles", file=sys.stderr, dynamic_ncols=True, leave=True)

    def update(robots: int, fence: int) -> None:
        bar.update(1)
        bar.set_postfix_str(f"robots {robots}, fence {fence}", refresh=False)

    return update, bar.close


def _check_out(path: str | None, name: str, no_video: bool) -> Path | None:
    if no_video:
        return None
    out = Path(path) if path else Path(f"{name}.mp4")
    if out.suffix.lower() not in VIDEO_EXTS:
        raise BadInput(f"--out: {out}: unsupported video extension {out.suffix!r} (use .mp4 or .gif)")
    writable("--out", out)
    return out


def _plan(scn: Scenario, a: argparse.Namespace) -> FramePlan:
    """The frame stride: --every, or the one that fits --duration (a headless pass counts steps)."""
    update, close_bar = _progress(a.quiet, "plan (headless)")
    try:
        plan = plan_frames(scn, fps=a.fps, duration=a.duration, progress=update)
    finally:
        close_bar()
    if not a.quiet:
        print(
            f"swarmphys: {plan.steps} physics steps: a frame every {plan.stride} steps, "
            f"{plan.seconds:.1f} s at {a.fps:g} frames/s ({speed_label(plan.speedup)})",
            file=sys.stderr,
        )
    return plan


def _parse_event(text: str) -> EventSpec:
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (2, 3):
        raise BadInput(f"--event {text}: expected X,Y or X,Y,LAMBDA (numbers)")
    return EventSpec((values[0], values[1]), *values[2:])


def _with_events(scn: Scenario, texts: list[str], law: str | None) -> Scenario:
    """The scenario with the --event events after its own, and --law; refused like the file's."""
    extra = [_parse_event(t) for t in texts]
    if not extra and law is None:
        return scn
    try:
        return scn.with_overrides(
            events=scn.events + tuple(extra), dispatch={"law": law} if law is not None else None
        )
    except ScenarioError as err:
        m = re.fullmatch(r"events\[(\d+)\]\.(\w+)", err.key)
        if m is None or int(m[1]) < len(scn.events):
            raise
        raise BadInput(f"--event {texts[int(m[1]) - len(scn.events)]}: {m[2]}: {err.problem}") from None


def _scenario(a: argparse.Namespace) -> Scenario:
    """The scenario the command line names, with its overrides and --event events."""
    overrides = coverage_overrides(a)
    if is_map_file(a.scenario):  # (load_map names the maps extra where it is missing)
        scn = load_map(a.scenario, **map_options(a), **overrides)
    else:
        given = [f for f in MAP_ONLY_OPTIONS if getattr(a, f) is not None]
        if given:
            flag = "--" + given[0].replace("_", "-")
            raise BadInput(f"{flag} applies only to a map file (.yaml), not to {a.scenario}")
        scn = load_scenario(a.scenario, radius=a.radius, visibility=a.visibility, **overrides)
    return _with_events(scn, a.event, a.law)


def _handler(a: argparse.Namespace) -> int:
    if (a.every is not None and a.every < 1) or a.fps <= 0 or a.duration <= 0:
        raise BadInput("--every must be >= 1, --fps and --duration > 0")
    if not 0.0 <= a.min_coverage <= 1.0:
        raise BadInput(f"--min-coverage must lie in [0, 1], got {a.min_coverage:g}")
    scn = _scenario(a)
    out = _check_out(a.out, scn.name, a.no_video)
    if a.state:
        writable("--state", Path(a.state))
    if a.trajectories:
        writable("--trajectories", Path(a.trajectories))
        why = check_path(a.trajectories, what="--trajectories FILE.parquet")
        if why is not None:
            raise BadInput(f"--trajectories: {a.trajectories}: {why}")
    driver = check_display("--view", "write a video instead with --out run.mp4") if a.view else None
    plan = None if a.every is not None or not (out or a.view or a.trajectories) else _plan(scn, a)
    every = a.every if plan is None else plan.stride
    viewer = None
    if a.view:
        viewer = Viewer(scn, size=fit_size(scn, a.size), fps=a.fps, stride=every, driver=driver)
    try:
        update, close_bar = _progress(a.quiet)
        try:
            with CtrlC() as ctrl_c:
                result = run(
                    scn,
                    video=out,
                    state=a.state,
                    trajectories=a.trajectories,
                    every=every,
                    plan=plan,
                    fps=a.fps,
                    size=a.size,
                    progress=update,
                    on_snapshot=viewer,
                    min_coverage=a.min_coverage,
                    stop=ctrl_c.reason,
                )
        finally:
            close_bar()
        if not a.quiet:
            video = str(out) if out else None
            print(
                summary_line(scn.name, result.metrics, video, result.dispatch, result.why_not, a.min_coverage)
            )
        if viewer is not None and not result.stopped:
            viewer.hold(result.last or result.final)  # the end stays on screen until q, Esc or close
    finally:
        if viewer is not None:
            viewer.close()
    if result.interrupted:
        return 130
    return 0 if result.ok else 1


RUN = Subcommand("run", "run coverage on a scenario and write a video and a state file", _arguments, _handler)
