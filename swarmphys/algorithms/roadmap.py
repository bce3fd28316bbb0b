"""Routes around walls through the covered network (beyond the thesis: its 10.2 limit).

The robots that stay where coverage put them stand in free space and see each other, so the
middle of every link between two of them is a point on an open line of sight. Those points
are the roadmap's nodes; two nodes are joined when a car can drive straight from one to the
other (`clear`, a look along the leg). A car's route is the shortest chain of such legs from
where it stands to its target, pulled tight (a waypoint is skipped when the leg past it is clear).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence

import networkx as nx

from swarmphys.algorithms.lattice import Lattice, pull_tight

__all__ = ["Roadmap", "link_midpoints"]

Point = tuple[float, float]
Clear = Callable[[Point, Point], bool]


def link_midpoints(positions: dict[int, Point], links: Sequence[tuple[int, int]]) -> list[Point]:
    """The middle of every link whose two robots have known positions."""
    out = []
    for a, b in links:
        if a in positions and b in positions:
            pa, pb = positions[a], positions[b]
            out.append(((pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0))
    return out


class Roadmap:
    """A graph of waypoints joined by clear straight legs no longer than `max_leg`; where it has
    no route, the `lattice` of standing spots (when given) is searched."""

    def __init__(
        self, points: Sequence[Point], clear: Clear, max_leg: float, lattice: Lattice | None = None
    ) -> None:
        self.points = list(points)
        self.clear = clear
        self.max_leg = max_leg
        self.lattice = lattice
        g: nx.Graph[int | str] = nx.Graph()  # nodes: point indices, and "start" / "goal" of a query
        g.add_nodes_from(range(len(self.points)))
        for i, p in enumerate(self.points):
            for j in range(i + 1, len(self.points)):
                q = self.points[j]
                d = math.dist(p, q)
                if d <= max_leg and clear(p, q):
                    g.add_edge(i, j, weight=d)
        self.graph = g

    def _attach(self, g: nx.Graph[int | str], name: str, p: Point, clear: Clear) -> None:
        g.add_node(name)
        for i, q in enumerate(self.points):
            d = math.dist(p, q)
            if d <= self.max_leg and clear(p, q):
                g.add_edge(name, i, weight=d)

    def route(self, start: Point, goal: Point, start_clear: Clear | None = None) -> list[Point] | None:
        """Waypoints from start to goal (goal last, start not included), or None when no chain of
        clear legs joins them. `start_clear` judges the legs that leave the start (a car that
        stands closer to a wall than the roadmap's margin may still drive away from it)."""
        first = start_clear or self.clear
        if first(start, goal):
            return [goal]
        g = self.graph.copy()
        self._attach(g, "start", start, first)
        self._attach(g, "goal", goal, self.clear)
        try:
            chain = nx.dijkstra_path(g, "start", "goal")
        except nx.NetworkXNoPath:
            return None if self.lattice is None else self.lattice.route(start, goal, self.clear, first)
        pts = [start] + [self.points[n] for n in chain[1:-1] if isinstance(n, int)] + [goal]
        return pull_tight(pts, self.clear, first)

    @staticmethod
    def length(start: Point, route: Sequence[Point]) -> float:
        return sum(math.dist(a, b) for a, b in itertools.pairwise([start, *route]))
