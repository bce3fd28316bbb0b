"""Where truth meets the algorithm in the coverage phase: robots perceive (the camera of the
episode) and the planner and the redundancy tracker get the views; the time each side takes."""

from __future__ import annotations

import time
from dataclasses import dataclass

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.redundancy import RedundancyTracker
from swarmphys.phases.episode import Episode

__all__ = ["Perception", "Timers"]


@dataclass
class Timers:
    """Wall-clock seconds a coverage run spent planning, in physics and perceiving."""

    planner: float = 0.0
    physics: float = 0.0
    sensing: float = 0.0


class Perception:
    """Hands what robots see to what they compute."""

    def __init__(
        self,
        episode: Episode,
        planner: CoveragePlanner,
        redundancy: RedundancyTracker,
        timers: Timers,
        remember: bool = False,
    ) -> None:
        self.episode, self.planner, self.redundancy, self.timers = episode, planner, redundancy, timers
        # robot -> the bearing (own frame) at which it last saw a robot a base station reaches:
        # what a robot cut off from the network remembers of the way back to it (`remember`:
        # only the homing motion's rejoin reads it)
        self.remember = remember
        self.last_link: dict[int, float] = {}

    def observe(self, slots: list[int]) -> None:
        """Perceive `slots` and their neighbours (old and new) and hand the views to the planner."""
        t0 = time.perf_counter()
        view = self.episode.view
        views = {s: view(s) for s in slots}
        around: set[int] = set()
        for s in slots:
            around.update(views[s])
            around.update(self.planner.neighbours(s))
        for s in around - views.keys():
            views[s] = view(s)
        t1 = time.perf_counter()
        self.planner.observe(views)
        self.redundancy.touch(self.planner.bearings, views)
        if self.remember:
            self._remember(views)
        self.timers.sensing += t1 - t0
        self.timers.planner += time.perf_counter() - t1

    def _remember(self, views: dict[int, dict[int, float]]) -> None:
        """Each robot that sees a robot a base station reaches keeps the bearing of the first."""
        hop, robot_at = self.planner.hop, self.episode.robot_at
        for s, v in views.items():
            linked = sorted(o for o in v if o in hop)
            if linked and s in robot_at:
                self.last_link[robot_at[s]] = v[linked[0]]
