"""Ctrl-C keeps what was done: the first SIGINT asks the run to end at the next physics step (its
state and video so far are written whole, `incomplete_reason: "interrupted"`, exit 130); a
second one exits at once (outputs are written to temporary files and renamed, so none is left
half-written)."""

from __future__ import annotations

import signal
import sys
from types import FrameType, TracebackType
from typing import Any

from swarmphys.phases.results import INTERRUPTED

__all__ = ["CtrlC"]


class CtrlC:
    """A context manager that turns the first SIGINT into a request to stop (see `reason`)."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: Any = None

    def reason(self) -> str | None:
        """ "interrupted" once Ctrl-C was pressed, else None (the run's `stop` callback)."""
        return INTERRUPTED if self.requested else None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.requested:  # the second Ctrl-C: at once
            signal.signal(signal.SIGINT, signal.default_int_handler)
            raise KeyboardInterrupt
        self.requested = True
        print(
            "\nswarmphys: interrupted; ending at the next physics step and keeping what was done "
            "(Ctrl-C again to quit at once)",
            file=sys.stderr,
        )

    def __enter__(self) -> CtrlC:
        try:
            self._previous = signal.signal(signal.SIGINT, self._handle)
        except ValueError:  # not the main thread: leave Ctrl-C as it is
            self._previous = None
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
