"""Command line: `swarmphys run`, `swarmphys scenarios`, ... A thin layer over the Python API.

Exit status: 0 coverage complete (and every event dispatched with every car at its target),
1 ended incomplete, 2 bad input (one message, no traceback), 3 an internal error (reported in
one line; nothing is left half-written), 130 interrupted.

This module only builds the parser from :data:`SUBCOMMANDS` and dispatches. Each subcommand is a
:class:`Subcommand` in its own module (cli/subcommand.py says how to declare one); a new one is
added to :data:`SUBCOMMANDS`. Handlers raise :class:`BadInput` (or ``ScenarioError``) for bad
input; :func:`main` turns it into one line and exit status 2.
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys
from collections.abc import Sequence
from importlib import metadata
from typing import NoReturn

from swarmphys.cli.import_map import IMPORT_MAP
from swarmphys.cli.run import RUN
from swarmphys.cli.scenarios import SCENARIOS
from swarmphys.cli.subcommand import BadInput, Subcommand
from swarmphys.cli.sweep import SWEEP
from swarmphys.cli.view import VIEW
from swarmphys.extras import MissingExtra
from swarmphys.scenario import ScenarioError

__all__ = ["SUBCOMMANDS", "main"]

SUBCOMMANDS: tuple[Subcommand, ...] = (RUN, SCENARIOS, IMPORT_MAP, VIEW, SWEEP)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (raised as BadInput), not usage text and exit, and
    an unknown option gets the nearest known ones as a suggestion."""

    known: tuple[str, ...] = ()  # every option string of every subcommand (set on the top parser)

    def error(self, message: str) -> NoReturn:
        raise BadInput(f"{message}{_suggestion(message, self.known)} (see `{self.prog} --help`)", self.prog)


def _suggestion(message: str, known: tuple[str, ...]) -> str:
    """ "; did you mean --visibility?" for an unrecognised option close to a known one."""
    m = re.match(r"unrecognized arguments: (\S+)", message)
    if m is None or not m[1].startswith("--"):
        return ""
    close = difflib.get_close_matches(m[1].split("=", 1)[0], known, n=2, cutoff=0.6)
    return f"; did you mean {' or '.join(close)}?" if close else ""


def _version() -> str:
    try:
        return metadata.version("swarmphys")
    except metadata.PackageNotFoundError:  # run from a source tree that was never installed
        from swarmphys import __version__

        return __version__


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="swarmphys", description="Bearing-only robot-swarm coverage on a pymunk physics world.")
    p.add_argument("--version", action="version", version=f"swarmphys {_version()}")
    sub = p.add_subparsers(dest="command", required=True)
    known: set[str] = set()
    for cmd in SUBCOMMANDS:
        sp = sub.add_parser(cmd.name, help=cmd.help, description=cmd.help)
        cmd.add_arguments(sp)
        known.update(o for a in sp._actions for o in a.option_strings if o.startswith("--"))
    p.known = tuple(sorted(known))
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """The `swarmphys` command: returns the exit status (never raises SystemExit)."""
    handlers = {cmd.name: cmd.handler for cmd in SUBCOMMANDS}
    try:
        args = _parser().parse_args(argv)
        return handlers[args.command](args)
    except SystemExit as e:  # --help and --version print and exit 0
        return e.code if isinstance(e.code, int) else 0
    except BadInput as e:
        print(f"{e.prog}: error: {e}", file=sys.stderr)
        return 2
    except (ScenarioError, MissingExtra) as e:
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
