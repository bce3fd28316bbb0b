"""Command line: `swarmphys run`, `swarmphys scenarios`. A thin layer over the Python API.

Exit status: 0 coverage complete, 1 ended incomplete, 2 bad input (one message, no traceback),
3 an internal error (reported in one line; nothing is left half-written).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from .scenario import DEFAULT_SCENARIO, ScenarioError, bundled_scenarios, load_scenario

__all__ = ["main"]

VIDEO_EXTS = (".mp4", ".gif")


class _BadInput(Exception):
    pass


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="swarmphys", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run coverage on a scenario and write a video and a state file")
    run.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"a scenario .toml file or a bundled name (default: {DEFAULT_SCENARIO})",
    )
    run.add_argument("--out", help="video file, .mp4 or .gif (default: <scenario name>.mp4)")
    run.add_argument("--state", help="write the state file (JSON) here")
    run.add_argument("--seed", type=int, help="fixes every random choice (overrides [coverage] seed)")
    run.add_argument("--radius", type=float, help="robot radius R")
    run.add_argument("--visibility", type=float, help="visibility r_v")
    run.add_argument("--max-robots", type=int, help="robots the base stations can emit in all")
    run.add_argument("--rules", choices=("swarmphys", "thesis"), help="deployment rules")
    run.add_argument("--every", type=int, default=4, help="a video frame every K physics steps (default 4)")
    run.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
    run.add_argument("--no-video", action="store_true", help="write no video (and no PNG)")
    run.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    sub.add_parser("scenarios", help="list the bundled scenarios")
    return p


def _progress(quiet: bool) -> tuple[Callable[[int, int], None] | None, Callable[[], None]]:
    if quiet:
        return None, lambda: None
    from tqdm import tqdm

    bar = tqdm(desc="coverage", unit=" cycles", file=sys.stderr, dynamic_ncols=True, leave=True)

    def update(robots: int, fence: int) -> None:
        bar.update(1)
        bar.set_postfix_str(f"robots {robots}, fence {fence}", refresh=False)

    return update, bar.close


def _writable(option: str, path: Path) -> None:
    """Refuse an output path before the run rather than after it."""
    parent = path.resolve().parent
    if path.is_dir():
        raise _BadInput(f"{option}: {path}: is a folder, not a file")
    if not parent.is_dir():
        raise _BadInput(f"{option}: {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise _BadInput(f"{option}: {path}: folder {parent} is not writable")


def _check_out(path: str | None, name: str, no_video: bool) -> Path | None:
    if no_video:
        return None
    out = Path(path) if path else Path(f"{name}.mp4")
    if out.suffix.lower() not in VIDEO_EXTS:
        raise _BadInput(f"--out: {out}: unsupported video extension {out.suffix!r} (use .mp4 or .gif)")
    _writable("--out", out)
    return out


def _cmd_run(a: argparse.Namespace) -> int:
    from .api import run

    if a.every < 1 or a.fps <= 0:
        raise _BadInput("--every must be >= 1 and --fps > 0")
    scn = load_scenario(
        a.scenario,
        seed=a.seed,
        radius=a.radius,
        visibility=a.visibility,
        max_robots=a.max_robots,
        rules=a.rules,
    )
    out = _check_out(a.out, scn.name, a.no_video)
    if a.state:
        _writable("--state", Path(a.state))
    update, close_bar = _progress(a.quiet)
    try:
        result = run(scn, video=out, state=a.state, every=a.every, fps=a.fps, progress=update)
    finally:
        close_bar()
    if not a.quiet:
        m = result.metrics
        verdict = "complete" if m["complete"] else f"INCOMPLETE ({m['incomplete_reason']})"
        print(
            f"{scn.name}: {verdict}; robots {m['robots']} (area bound {m['bound_area']}, "
            f"ratio {m['ratio']:.3f}); coverage {m['coverage_fraction']:.4f}; "
            f"{m['steps']} cycles, {m['physics_steps']} physics steps, {m['wall_time_s']:.2f} s"
            + (f"; video {out}" if out else ""),
            file=sys.stderr,
        )
    return 0 if result.complete else 1


def _cmd_scenarios(a: argparse.Namespace) -> int:
    for name, path in bundled_scenarios().items():
        try:
            desc = load_scenario(path).description
        except ScenarioError as e:  # pragma: no cover - bundled files are tested
            desc = f"(invalid: {e})"
        mark = " (default)" if name == DEFAULT_SCENARIO else ""
        print(f"{name}{mark}: {desc}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return {"run": _cmd_run, "scenarios": _cmd_scenarios}[args.command](args)
    except (ScenarioError, _BadInput) as e:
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
