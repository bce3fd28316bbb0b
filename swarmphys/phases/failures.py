"""Robots that fail (8.1.4): a failed robot stops for good, its body stays where it stood as an
inert obstacle, and its neighbours drop their links to it (the hole is then refilled)."""

from __future__ import annotations

import numpy as np

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.redundancy import RedundancyTracker
from swarmphys.phases.episode import Episode
from swarmphys.phases.live import LiveCoverage

__all__ = ["Failures"]


class Failures:
    """Lets robots of the episode fail, at random or on request."""

    def __init__(
        self,
        episode: Episode,
        planner: CoveragePlanner,
        redundancy: RedundancyTracker,
        live: LiveCoverage,
        rng: np.random.Generator,
    ) -> None:
        self.episode, self.planner, self.redundancy, self.live, self.rng = (
            episode,
            planner,
            redundancy,
            live,
            rng,
        )
        self.p_failure = episode.scn.coverage.p_failure

    def maybe_fail(self) -> None:
        """With probability p_failure a random alive robot (not a base station) fails (8.1.4).

        Drawn once per deployment step that placed a robot: the thesis's iteration deploys a
        robot, while our cycles also count rejected test drives, which take a fraction of the
        time; drawn per cycle, p_failure = 1/3 would kill robots faster than they are placed."""
        p = self.p_failure
        if p <= 0.0 or self.rng.random() >= p:
            return
        ep = self.episode
        slots = sorted(s for s in ep.robot_at if s not in ep.bases)
        if slots:
            self.fail(slots[int(self.rng.integers(len(slots)))])

    def fail(self, slot: int) -> int:
        """The robot in `slot` stops for good: its body stays as an inert STATIC obstacle, it
        answers no message, and its neighbours drop their links to it. Returns its id."""
        ep = self.episode
        rid = ep.robot_at.pop(slot)
        del ep.slot_of[rid]
        del ep.slot_pos[slot]
        ep.dead[rid] = ep.world.position(rid)
        ep.say(f"robot {rid} failed")
        near = sorted(self.planner.neighbours(slot))
        self.redundancy.forget(slot)
        self.planner.drop_slot(slot, reopen=True)
        self.redundancy.touch(self.planner.bearings, near)
        self.live.retrack()
        return rid
