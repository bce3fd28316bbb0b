"""What a `swarmphys` subcommand is, and the error its handler raises for bad input.

Every subcommand lives in its own module of this package and declares itself the one way, as a
module constant ``NAME = Subcommand(name, help, add_arguments, handler)``; cli/app.py lists those
constants and dispatches to them. A subcommand module imports this module (and cli/options.py),
never cli/app.py.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["BadInput", "Subcommand"]


class BadInput(Exception):
    """Bad command-line input: reported as one line, exit status 2, prefixed by `prog` (the
    command that refused it: "swarmphys" or "swarmphys run")."""

    def __init__(self, message: str, prog: str = "swarmphys") -> None:
        super().__init__(message)
        self.prog = prog


@dataclass(frozen=True)
class Subcommand:
    """One `swarmphys NAME ...` command: its arguments and the handler that returns the exit status."""

    name: str
    help: str  # one line: the subcommand's entry in `swarmphys --help` and its description
    add_arguments: Callable[[argparse.ArgumentParser], None]
    handler: Callable[[argparse.Namespace], int]
