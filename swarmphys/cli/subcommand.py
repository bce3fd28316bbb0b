"""What a `swarmphys` subcommand is, and the error its handler raises for bad input.

Kept apart from cli.py so that a subcommand living in its own module can import these without
importing cli.py (which imports every subcommand).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["BadInput", "Subcommand"]


class BadInput(Exception):
    """Bad command-line input: reported as one line, exit status 2."""


@dataclass(frozen=True)
class Subcommand:
    """One `swarmphys NAME ...` command: its arguments and the handler that returns the exit status."""

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    handler: Callable[[argparse.Namespace], int]
