"""Rendering of runs: frames (pygame, headless), MP4/GIF videos and PNG stills.

pygame is imported lazily, inside the functions and classes, so importing
:mod:`swarmphys` or this package never needs pygame.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from swarmphys.render.draw import FrameRenderer
from swarmphys.render.recorder import Recorder
from swarmphys.render.video import VideoWriter, open_writer, save_png

if TYPE_CHECKING:  # pragma: no cover
    from swarmphys.scenario.spec import Scenario
    from swarmphys.snapshot import Snapshot

__all__ = ["FrameRenderer", "Recorder", "VideoWriter", "open_writer", "render_png", "save_png"]


def render_png(
    scn: Scenario,
    snapshot: Snapshot,
    path: str | os.PathLike[str],
    size: tuple[int, int] = (960, 720),
) -> Path:
    """Render one snapshot of ``scn`` and write it as a PNG (atomically); returns the path."""
    return save_png(FrameRenderer(scn, size=size).render(snapshot), path)
