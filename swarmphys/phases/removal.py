"""Redundant robots leave the network (8.1.3, Algorithm 1's removeUseless): a useless robot
whose going opens no hole drives back along the network and leaves at its base station."""

from __future__ import annotations

import time

import numpy as np

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.redundancy import RedundancyTracker, Without, opens_hole
from swarmphys.control.drives import Controller
from swarmphys.phases.episode import Episode
from swarmphys.phases.live import LiveCoverage
from swarmphys.phases.perception import Timers

__all__ = ["REMOVAL_TRIES", "Removal"]

# Useless robots a cycle tries to remove before it gives up until the next cycle (8.1.3 removes
# one per iteration; the final clean-up tries them all).
REMOVAL_TRIES = 3
# A robot driving home counts a waypoint of its route passed within this fraction of r_v.
_HOME_NEAR = 0.25


class Removal:
    """Finds and removes redundant robots of the episode; counts them."""

    def __init__(
        self,
        episode: Episode,
        planner: CoveragePlanner,
        redundancy: RedundancyTracker,
        controller: Controller,
        live: LiveCoverage,
        timers: Timers,
        rng: np.random.Generator,
    ) -> None:
        self.episode, self.planner, self.redundancy = episode, planner, redundancy
        self.controller, self.live, self.timers, self.rng = controller, live, timers, rng
        self.p_rim = episode.scn.coverage.p_rim
        self.removed = 0
        self.return_failures = 0  # removed robots that could not drive all the way home

    def remove_redundant(self, final: bool = False) -> bool:
        """Algorithm 1's removeUseless: with probability p_rim (always in the final clean-up) one
        useless robot leaves: it must open no hole, judged first on the bearings the network has
        and then on fresh perceptions of its neighbours without it; it then drives back along the
        network to its base station and leaves there. True if a robot left."""
        t0 = time.perf_counter()
        cands = self.redundancy.candidates(self.planner.bearings, self.planner.bases)
        self.timers.planner += time.perf_counter() - t0
        if not cands or (not final and self.rng.random() >= self.p_rim):
            return False
        order = self.rng.permutation(len(cands))
        if not final:  # a cycle tries a few, so a crowd of candidates that may not go costs little
            order = order[:REMOVAL_TRIES]
        return any(self._remove(int(cands[k])) for k in order)

    def _remove(self, q: int) -> bool:
        ep, planner = self.episode, self.planner
        b, tol = planner.bearings, planner.tol
        if q not in planner.hop:
            return False  # cut off from every base station: it has no way home
        near = sorted(b[q])
        planner.computing.update([q, *near])
        if opens_hole(b, Without(b, q), near, tol):
            self.redundancy.reject(q)
            return False
        rid = ep.robot_at[q]
        del ep.slot_of[rid]  # its neighbours look again, without it (the re-check)
        t0 = time.perf_counter()
        fresh = {s: ep.view(s) for s in near}
        self.timers.sensing += time.perf_counter() - t0
        if opens_hole(b, Without(b, q, fresh), near, tol):
            ep.slot_of[rid] = q  # it stays
            self.redundancy.reject(q)
            return False
        route = [ep.slot_pos[s] for s in reversed(planner.path_to(q)[:-1])]  # ends at the base
        del ep.robot_at[q]
        del ep.slot_pos[q]
        self.redundancy.forget(q)
        planner.drop_slot(q)
        planner.observe(fresh)
        self.redundancy.touch(planner.bearings, near)
        self.removed += 1
        self.live.retrack()
        self._drive_home(rid, route)
        return True

    def _drive_home(self, rid: int, route: list[tuple[float, float]]) -> None:
        """A removed robot drives back along the network and enters its base station."""
        ep = self.episode
        t0 = time.perf_counter()
        ep.moving = {rid}
        ep.say(f"redundant robot {rid} drives home")
        ep.world.set_passes_bases(rid, True)
        try:
            if not self.controller.drive_route(rid, route, near=_HOME_NEAR * ep.scn.robot.visibility):
                self.return_failures += 1  # wedged on the way: it is taken out where it stopped
        finally:  # (a run stopped on the way still counts it removed)
            ep.world.remove_robot(rid)
        ep.moving = set()
        ep.say("")
        self.timers.physics += time.perf_counter() - t0
