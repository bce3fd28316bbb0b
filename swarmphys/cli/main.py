"""Command line: `swarmphys run`, `swarmphys scenarios`, ... A thin layer over the Python API.

Exit status: 0 coverage complete (and every event dispatched with every car at its target),
1 ended incomplete, 2 bad input (one message, no traceback), 3 an internal error (reported in
one line; nothing is left half-written).

Each subcommand is a :class:`Subcommand` (its arguments and its handler); a new one lives in its
own module and is added to :data:`SUBCOMMANDS`. Handlers raise :class:`BadInput` (or
``ScenarioError``) for bad input; :func:`main` turns it into one line and exit status 2.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn

from swarmphys.cli import import_map as cmd_import_map
from swarmphys.cli import view as replay
from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.cli.summary import summary_line
from swarmphys.cli.sweep import SWEEP
from swarmphys.scenario.spec import (
    DEFAULT_SCENARIO,
    LAWS,
    EventSpec,
    Scenario,
    ScenarioError,
    bundled_scenarios,
    load_scenario,
)

__all__ = ["SUBCOMMANDS", "BadInput", "Subcommand", "check_display", "frame_size", "main", "writable"]

VIDEO_EXTS = (".mp4", ".gif")


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (raised as BadInput), not usage text and exit."""

    def error(self, message: str) -> NoReturn:
        raise BadInput(f"{self.prog}: {message} (see `{self.prog} --help`)")


def _run_arguments(run: argparse.ArgumentParser) -> None:
    run.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"a scenario .toml file, a bundled name or a ROS map .yaml (default: {DEFAULT_SCENARIO})",
    )
    run.add_argument("--out", help="video file, .mp4 or .gif (default: <scenario name>.mp4)")
    run.add_argument("--state", help="write the state file (JSON) here")
    run.add_argument("--seed", type=int, help="fixes every random choice (overrides [coverage] seed)")
    run.add_argument("--radius", type=float, help="robot radius R")
    run.add_argument("--visibility", type=float, help="visibility r_v")
    run.add_argument("--max-robots", type=int, help="robots the base stations can emit in all")
    run.add_argument("--rules", choices=("swarmphys", "thesis"), help="deployment rules")
    run.add_argument("--p-rim", type=float, help="probability of removing a redundant robot a cycle")
    run.add_argument("--p-failure", type=float, help="probability that a random robot fails per cycle")
    run.add_argument("--placement-noise", type=float, help="r_p: standard deviation of placement error")
    run.add_argument("--bearing-noise", type=float, help="standard deviation of every bearing, radians")
    run.add_argument("--full-check-every", type=int, help="cycles between whole-graph fence checks")
    run.add_argument(
        "--source-protocol",
        choices=("share", "closest"),
        help="how base stations share a step: a base with no item of its own takes one too (share, "
        "the swarmphys rules' default) or deploys only items closest to it (closest, 8.1.5)",
    )
    for flag, what in (
        ("frontier-only", "fictitious exceptions skip the fence test (forgetting factor, 8.1.4)"),
        ("parallel-bases", "base stations deploy in the same step (8.1.5)"),
        ("relax-junction", "relax the mesh where two base stations' networks meet"),
        (
            "second-chances",
            "(swarmphys rules) wall-following drives: a second chance for an item a "
            "wall stopped, push movers round wall corners",
        ),
        (
            "screen-second-chances",
            "(swarmphys rules) no second chance where the first drive met a wall head on that "
            "robots watch both ways",
        ),
    ):
        run.add_argument(f"--{flag}", action=argparse.BooleanOptionalAction, default=None, help=what)
    run.add_argument(
        "--event",
        action="append",
        default=[],
        metavar="X,Y[,LAMBDA]",
        help="an event after coverage at (X, Y) with amplitude LAMBDA (default 1); repeatable, "
        "added after the scenario's [[events]]",
    )
    run.add_argument("--law", choices=LAWS, help="the cars' control law (overrides [dispatch] law)")
    run.add_argument(
        "--every",
        type=int,
        help="a frame every K physics steps (default: as many as make the video last --duration seconds)",
    )
    run.add_argument(
        "--duration", type=float, default=60.0, help="seconds of video for the run, then 2 s of its end (60)"
    )
    run.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
    run.add_argument(
        "--size", type=frame_size, help="the box the frame fits in, WxH (default: a robot is a few pixels)"
    )
    run.add_argument("--view", action="store_true", help="show the run live in a window (keys: README)")
    run.add_argument("--no-video", action="store_true", help="write no video (and no PNG)")
    run.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    cmd_import_map.add_map_options(run)


def frame_size(text: str) -> tuple[int, int]:
    """argparse type of --size: WxH, each side 64 to 8192 pixels."""
    w, sep, h = text.lower().partition("x")
    if sep and w.isdigit() and h.isdigit() and 64 <= int(w) <= 8192 and 64 <= int(h) <= 8192:
        return int(w), int(h)
    raise argparse.ArgumentTypeError(f"expected WxH, each from 64 to 8192 pixels, got {text!r}")


VIEW_DRIVER_ENV = "SWARMPHYS_VIEW_DRIVER"  # names the window's SDL driver, skipping the display check


def check_display(option: str, instead: str) -> str | None:
    """Before anything runs: the SDL driver for a window, or BadInput saying there is no display."""
    from swarmphys.render.viewer import NoDisplay, open_display

    driver = os.environ.get(VIEW_DRIVER_ENV) or None
    try:
        open_display(driver)
    except NoDisplay as e:
        raise BadInput(f"{option}: {e}; {instead}") from None
    return driver


def _progress(
    quiet: bool, desc: str = "coverage"
) -> tuple[Callable[[int, int], None] | None, Callable[[], None]]:
    if quiet:
        return None, lambda: None
    from tqdm import tqdm

    bar = tqdm(desc=desc, unit=" cycles", file=sys.stderr, dynamic_ncols=True, leave=True)

    def update(robots: int, fence: int) -> None:
        bar.update(1)
        bar.set_postfix_str(f"robots {robots}, fence {fence}", refresh=False)

    return update, bar.close


def writable(option: str, path: Path) -> None:
    """Refuse an output path before the run rather than after it."""
    parent = path.resolve().parent
    if path.is_dir():
        raise BadInput(f"{option}: {path}: is a folder, not a file")
    if not parent.is_dir():
        raise BadInput(f"{option}: {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise BadInput(f"{option}: {path}: folder {parent} is not writable")


def _check_out(path: str | None, name: str, no_video: bool) -> Path | None:
    if no_video:
        return None
    out = Path(path) if path else Path(f"{name}.mp4")
    if out.suffix.lower() not in VIDEO_EXTS:
        raise BadInput(f"--out: {out}: unsupported video extension {out.suffix!r} (use .mp4 or .gif)")
    writable("--out", out)
    return out


_COVERAGE_OPTIONS = (
    "p_rim",
    "p_failure",
    "placement_noise",
    "bearing_noise",
    "full_check_every",
    "frontier_only",
    "parallel_bases",
    "relax_junction",
    "second_chances",
    "screen_second_chances",
    "source_protocol",
)


def _coverage_overrides(a: argparse.Namespace) -> dict[str, object]:
    """The [coverage] keys given on the command line (unset options are None and ignored)."""
    return {k: getattr(a, k) for k in _COVERAGE_OPTIONS}


def _plan(scn: Scenario, a: argparse.Namespace) -> int:
    """The frame stride: --every, or the one that fits --duration (a headless pass counts steps)."""
    from swarmphys.api import plan_frames
    from swarmphys.render.draw import speed_label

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
    return plan.stride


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


def _cmd_run(a: argparse.Namespace) -> int:
    from swarmphys.api import run
    from swarmphys.scenario.maps import is_map_file, load_map

    if (a.every is not None and a.every < 1) or a.fps <= 0 or a.duration <= 0:
        raise BadInput("--every must be >= 1, --fps and --duration > 0")
    overrides = {"seed": a.seed, "max_robots": a.max_robots, "rules": a.rules, **_coverage_overrides(a)}
    if is_map_file(a.scenario):
        scn = load_map(a.scenario, **cmd_import_map.map_options(a), **overrides)
    else:
        given = [
            f for f in ("base", "free_thresh", "occupied_thresh", "resolution") if getattr(a, f) is not None
        ]
        if given:
            flag = "--" + given[0].replace("_", "-")
            raise BadInput(f"{flag} applies only to a map file (.yaml), not to {a.scenario}")
        scn = load_scenario(a.scenario, radius=a.radius, visibility=a.visibility, **overrides)
    scn = _with_events(scn, a.event, a.law)
    out = _check_out(a.out, scn.name, a.no_video)
    if a.state:
        writable("--state", Path(a.state))
    driver = check_display("--view", "write a video instead with --out run.mp4") if a.view else None
    every = a.every if a.every is not None or not (out or a.view) else _plan(scn, a)
    viewer = None
    if a.view:
        from swarmphys.render.plan import fit_size
        from swarmphys.render.viewer import Viewer

        viewer = Viewer(scn, size=fit_size(scn, a.size), fps=a.fps, stride=every, driver=driver)
    try:
        update, close_bar = _progress(a.quiet)
        try:
            result = run(
                scn,
                video=out,
                state=a.state,
                every=every,
                fps=a.fps,
                size=a.size,
                progress=update,
                on_snapshot=viewer,
            )
        finally:
            close_bar()
        if not a.quiet:
            video = str(out) if out else None
            print(summary_line(scn.name, result.metrics, video, result.dispatch), file=sys.stderr)
        if viewer is not None and not result.stopped:
            viewer.hold(result.last or result.final)  # the end stays on screen until q, Esc or close
    finally:
        if viewer is not None:
            viewer.close()
    return 0 if result.complete and result.events_handled else 1


def _cmd_scenarios(a: argparse.Namespace) -> int:
    for name, path in bundled_scenarios().items():
        try:
            desc = load_scenario(path).description
        except ScenarioError as e:  # pragma: no cover - bundled files are tested
            desc = f"(invalid: {e})"
        mark = " (default)" if name == DEFAULT_SCENARIO else ""
        print(f"{name}{mark}: {desc}")
    return 0


SUBCOMMANDS: tuple[Subcommand, ...] = (
    Subcommand(
        "run", "run coverage on a scenario and write a video and a state file", _run_arguments, _cmd_run
    ),
    Subcommand("scenarios", "list the bundled scenarios", lambda p: None, _cmd_scenarios),
    Subcommand("import-map", "write a ROS map (YAML + image) as a scenario file", *cmd_import_map.COMMAND),
    Subcommand("view", replay.HELP, replay.add_arguments, replay.handle),
    SWEEP,
)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="swarmphys", description="Bearing-only robot-swarm coverage on a pymunk physics world.")
    sub = p.add_subparsers(dest="command", required=True)
    for cmd in SUBCOMMANDS:
        cmd.add_arguments(sub.add_parser(cmd.name, help=cmd.help, description=cmd.help))
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """The `swarmphys` command: returns the exit status (never raises SystemExit)."""
    handlers = {cmd.name: cmd.handler for cmd in SUBCOMMANDS}
    try:
        args = _parser().parse_args(argv)
        return handlers[args.command](args)
    except SystemExit as e:  # --help and --version print and exit 0
        return e.code if isinstance(e.code, int) else 0
    except (ScenarioError, BadInput) as e:
        print(f"swarmphys: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("swarmphys: interrupted; no output was left half-written", file=sys.stderr)
        return 130
    except Exception as e:  # a failure of ours or of the machine, not of the input
        print(f"swarmphys: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
