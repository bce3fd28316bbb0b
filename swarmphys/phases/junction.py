"""Relaxing the junction where the networks of different base stations met (9.4): a few local
moves toward the hexagonal lattice, on bearings only; a move that would open a hole or does not
make its robot's neighbour distances more even is undone."""

from __future__ import annotations

import math
from typing import Any

from swarmphys.algorithms.coverage import CoveragePlanner
from swarmphys.algorithms.redundancy import RedundancyTracker, Without, opens_hole
from swarmphys.algorithms.relax import relax_move, spread
from swarmphys.analysis.voronoi import hexagonality, voronoi_cells
from swarmphys.control.drives import Controller
from swarmphys.phases.episode import Episode
from swarmphys.phases.live import LiveCoverage
from swarmphys.phases.perception import Perception

__all__ = ["Junction"]


class Junction:
    """The relaxation of one episode's junction, and its figures for the state file."""

    def __init__(
        self,
        episode: Episode,
        planner: CoveragePlanner,
        redundancy: RedundancyTracker,
        controller: Controller,
        perception: Perception,
        live: LiveCoverage,
    ) -> None:
        self.episode, self.planner, self.redundancy = episode, planner, redundancy
        self.controller, self.perception, self.live = controller, perception, live
        self.figures: dict[str, Any] = {}  # the junction_* metrics, once relaxed

    def relax(self, sweeps: int = 3) -> None:
        """Where networks from different base stations meet, a few local moves toward the
        hexagonal lattice (relax.py, bearings only). The junction's hexagonality (share of its
        interior Voronoi cells with six sides) is measured before and after."""
        ep = self.episode
        if len(ep.bases) < 2 or not ep.scn.coverage.relax_junction:
            return
        band = self._band()
        if not band:
            return
        before = self._band_hexagonality(band)
        ep.say("relaxing the junction")
        moves = 0
        for _ in range(sweeps):
            moves += sum(self._relax(s) for s in band if s in ep.robot_at)
        self.figures = {
            "junction_robots": len(band),
            "junction_hexagonality_before": before,
            "junction_hexagonality_after": self._band_hexagonality(band),
            "junction_moves": moves,
        }
        self.live.retrack()
        ep.say("")

    def _band(self) -> list[int]:
        """Slots (not bases) with a neighbour reached from another base, and their neighbours."""
        b, planner = self.planner.bearings, self.planner
        root = {s: planner.root(s) for s in b if s in planner.hop}
        edge = {s for s in root if any(root.get(n, root[s]) != root[s] for n in b[s])}
        band = edge | {n for s in edge for n in b[s]}
        ep = self.episode
        return sorted(s for s in band if s not in ep.bases and s in ep.robot_at)

    def _band_hexagonality(self, band: list[int]) -> float | None:
        ep = self.episode
        slots = sorted(ep.robot_at)
        cells = voronoi_cells(ep.scn, [ep.slot_pos[s] for s in slots])
        where = {s: k for k, s in enumerate(slots)}
        h = hexagonality([cells[where[s]] for s in band])
        return None if h is None else round(h, 4)

    def _relax(self, s: int) -> bool:
        ep = self.episode
        b, tol = self.planner.bearings, self.planner.tol
        move = relax_move(b, s)
        was = spread(b, s)
        if move is None or was is None:
            return False
        rid = ep.robot_at[s]
        p = ep.slot_pos[s]
        # the controller realises the bearing-defined goal (7.2.2): along move.bearing by
        # move.length times the distance to move.ref
        a = ep.world.angle(rid) + move.bearing
        d = move.length * math.dist(p, ep.slot_pos[move.ref])
        ep.moving = {rid}
        self.controller.move_all({rid: (p[0] + d * math.cos(a), p[1] + d * math.sin(a))}, avoid=True)
        ep.slot_pos[s] = ep.world.position(rid)
        fresh = {s: ep.view(s)}
        for n in set(b[s]) | set(fresh[s]):
            fresh[n] = ep.view(n)
        after = Without(b, None, fresh)
        better = spread(after, s)
        if better is not None and better < was and not opens_hole(b, after, fresh, tol):
            self.planner.observe(fresh)
            self.redundancy.touch(self.planner.bearings, fresh)
            ep.moving = set()
            return True
        self.controller.move_all({rid: p}, avoid=True)  # undo: back to its place
        ep.slot_pos[s] = ep.world.position(rid)
        if math.dist(ep.slot_pos[s], p) > self.controller.tolerance:
            self.perception.observe([s])
        ep.moving = set()
        return False
