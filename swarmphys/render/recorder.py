"""Recorder: turns the snapshots of a running simulation into a video, frame by frame."""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from swarmphys.render.draw import FrameRenderer
from swarmphys.render.video import open_writer

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.render.plan import FramePlan
    from swarmphys.scenario.spec import Scenario
    from swarmphys.snapshot import Snapshot

__all__ = ["Recorder"]


class Recorder:
    """Callable sink for `run_coverage(on_snapshot=...)`; writes MP4 or GIF by the extension.

    Use as a context manager: on an exception nothing is left at the output path.
    """

    def __init__(
        self,
        scn: Scenario,
        path: str | os.PathLike[str],
        fps: float = 30.0,
        size: tuple[int, int] = (960, 720),
        speedup: float | None = None,
        plan: FramePlan | None = None,
    ) -> None:
        self.renderer = FrameRenderer(scn, size=size, speedup=speedup)
        self.plan = plan  # with idle cycles: their frames pass plan.fast times faster
        self.writer = open_writer(path, fps=fps, size=self.renderer.size)
        self.path = Path(path)
        self.last: Snapshot | None = None

    def __call__(self, snapshot: Snapshot) -> None:
        self.last = snapshot
        plan = self.plan
        if plan is not None and plan.fast > 1 and snapshot.dispatch is None and plan.hurried(snapshot.step):
            if not plan.keeps(snapshot.step):
                return
            note = f"fast-forward x{plan.fast}: no robot placed in this cycle"
            snapshot = replace(snapshot, caption=f"{snapshot.caption}   {note}" if snapshot.caption else note)
        self.writer.add(self.renderer.render(snapshot))

    def finish(self, final: Snapshot | None = None, hold: int = 0) -> Path:
        """Append the final frame `hold` times (a still at the end), then close the file."""
        if final is not None:
            for _ in range(hold):
                self.writer.add(self.renderer.render(final))
        return self.writer.close()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: object) -> None:
        if exc_type is not None:
            self.writer.abort()
