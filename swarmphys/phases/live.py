"""The coverage fraction the video captions show while a run goes on, robot by robot (the
final metric is computed afresh from the final network)."""

from __future__ import annotations

from swarmphys.analysis.metrics import CoverageTracker
from swarmphys.phases.episode import Episode

__all__ = ["LiveCoverage"]


class LiveCoverage:
    """Adds each placed slot's disc of vision to a grid and shows the fraction on the episode's
    frames; does nothing unless switched on (it costs time a headless run does not need)."""

    def __init__(self, episode: Episode, enabled: bool) -> None:
        self.episode = episode
        scn = episode.scn
        self._tracker = CoverageTracker(scn, scn.robot.visibility / 8) if enabled else None

    def track(self, slots: list[int]) -> None:
        """The robots of `slots` now stand where they see from."""
        if self._tracker is not None:
            for s in slots:
                self._tracker.add(self.episode.slot_pos[s])
            self.episode.show_coverage(self._tracker.fraction)

    def retrack(self) -> None:
        """The fraction afresh (a robot left or moved: the tracker only adds)."""
        if self._tracker is not None:
            scn = self.episode.scn
            self._tracker = CoverageTracker(scn, scn.robot.visibility / 8)
            self.track(list(self.episode.robot_at))
