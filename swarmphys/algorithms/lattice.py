"""A fine lattice of standing spots, for routes the roadmap of link midpoints misses.

The roadmap's nodes are the middles of links between standing robots; a gap between two
obstacles that no link crosses has no node in it, and a straight leg through it at a slant
does not keep the car's clearance. The lattice covers a box around the event with spots
`step` apart (a spot counts when a car's body with its clearance fits there, the same look
as a leg's); spots next to each other (eight neighbours) are joined. A gap wide enough for
the car's clearance band holds a spot whenever the band is wider than `step`.

Two clear spots at most step * sqrt(2) apart are joined without a look along the leg: the disc
swept between them can meet a convex obstacle only within (step / 2)^2 / (2 * clearance) of
its edge (3 mm for step = 0.042 m, clearance = 0.21 m), well inside a car's look-ahead margin.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable

__all__ = ["Lattice", "pull_tight"]

Point = tuple[float, float]
Node = tuple[int, int]
Clear = Callable[[Point, Point], bool]

_GOAL_CELLS = 6  # how far round a goal with no free spot next to it the lattice looks
_PULL = 40  # a leg of a pulled-tight route skips at most this many lattice spots
_STEPS = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0)]


class Lattice:
    """Spots step apart in the box [lo, hi]; `spot(p)` says whether a car fits at p."""

    def __init__(self, spot: Callable[[Point], bool], step: float, lo: Point, hi: Point) -> None:
        if step <= 0.0:
            raise ValueError(f"step must be positive, got {step}")
        self.spot, self.step = spot, step
        self.lo = (math.floor(lo[0] / step), math.floor(lo[1] / step))
        self.hi = (math.ceil(hi[0] / step), math.ceil(hi[1] / step))
        self._free: dict[Node, bool] = {}
        self._floods: dict[Point, dict[Node, tuple[float, Node | None]]] = {}

    def point(self, n: Node) -> Point:
        return (n[0] * self.step, n[1] * self.step)

    def free(self, n: Node) -> bool:
        """The node is inside the box and a car fits there (each spot looked at once)."""
        if not (self.lo[0] <= n[0] <= self.hi[0] and self.lo[1] <= n[1] <= self.hi[1]):
            return False
        if n not in self._free:
            self._free[n] = self.spot(self.point(n))
        return self._free[n]

    def _near(self, p: Point, clear: Clear, cells: int = 2) -> list[Node]:
        """Free nodes within `cells` steps of p that a clear leg joins to p."""
        cx, cy = round(p[0] / self.step), round(p[1] / self.step)
        out = []
        for dx, dy in itertools.product(range(-cells, cells + 1), repeat=2):
            n = (cx + dx, cy + dy)
            if self.free(n) and clear(p, self.point(n)):
                out.append(n)
        return out

    def _flood(self, start: Point, first: Clear) -> dict[Node, tuple[float, Node | None]]:
        """Every node reachable from start: its distance along the lattice and its parent."""
        if start in self._floods:
            return self._floods[start]
        best: dict[Node, tuple[float, Node | None]] = {}
        tie = itertools.count()  # equal distances never compare the parents
        heap: list[tuple[float, int, Node, Node | None]] = [
            (math.dist(start, self.point(n)), next(tie), n, None) for n in self._near(start, first)
        ]
        heapq.heapify(heap)
        while heap:
            d, _, n, parent = heapq.heappop(heap)
            if n in best:
                continue
            best[n] = (d, parent)
            for dx, dy in _STEPS:
                m = (n[0] + dx, n[1] + dy)
                if m not in best and self.free(m):
                    heapq.heappush(heap, (d + self.step * math.hypot(dx, dy), next(tie), m, n))
        self._floods[start] = best
        return best

    def route(
        self, start: Point, goal: Point, clear: Clear, first: Clear | None = None
    ) -> list[Point] | None:
        """Waypoints from start to goal (goal last, start not included) through the lattice, pulled
        tight with `clear` (`first` for the legs that leave the start), or None."""
        first = first or clear
        reached = self._flood(start, first)
        ends = [n for n in self._near(goal, clear) if n in reached]
        if not ends:  # a goal in a tight spot (a car's, between others): look farther round it
            ends = [n for n in self._near(goal, clear, _GOAL_CELLS) if n in reached]
        if not ends:
            return None
        end = min(ends, key=lambda n: reached[n][0] + math.dist(self.point(n), goal))
        chain: list[Point] = [goal]
        n: Node | None = end
        while n is not None:
            chain.append(self.point(n))
            n = reached[n][1]
        return pull_tight([start, *reversed(chain)], clear, first, _PULL)


def pull_tight(pts: list[Point], clear: Clear, first: Clear, reach: int | None = None) -> list[Point]:
    """The chain pts (start first) pulled tight: from each waypoint, a jump to the farthest later
    one (at most `reach` on) with a clear leg, `first` judging the legs that leave the start.
    Returns the waypoints after the start."""
    out, i = [], 0
    while i < len(pts) - 1:
        look = first if i == 0 else clear
        far = len(pts) - 1 if reach is None else min(len(pts) - 1, i + reach)
        j = next(j for j in range(far, i, -1) if j == i + 1 or look(pts[i], pts[j]))
        out.append(pts[j])
        i = j
    return out
