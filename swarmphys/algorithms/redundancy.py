"""Redundant robots (8.1.3), found from angles alone, and the test that a removal opens no hole.

A robot q is useless when it lies inside a 2-simplex {i, j, k} of its neighbours (it measures
theta_ij + theta_jk + theta_ki = 2 pi) or is the middle of a degenerate 2-simplex (it measures
pi between two neighbours that see each other). Both tests use only the bearings q measures and
which of its neighbours see each other, i.e. what its neighbours tell it.

Tolerances (documented, used with exact bearings too):
- inside: every angle q measures between two of i, j, k must stay `INSIDE_MARGIN` (plus the
  noise tolerance) short of pi, so a q on (or, with noisy bearings, near) an edge of the
  triangle is not taken for an interior one. Read literally, "beta = 2 pi" holds on the edge too.
- degenerate: the angle must be within `DEGENERATE_TOL` of pi. Three robots resting on one
  straight wall are collinear to within the physics slop (2 % of R), far inside 3 degrees.

Whether a candidate may go is decided by `opens_hole`: with it gone, no edge among its
neighbours may have a side without a 2-simplex that had one, no neighbour may see a wider
empty wedge, and its neighbours must stay connected among themselves (so the network does).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping

from swarmphys.algorithms.rips import Bearings, angular_gaps, ccw_angle, uncovered_sides

__all__ = [
    "DEGENERATE_TOL",
    "INSIDE_MARGIN",
    "RedundancyTracker",
    "Without",
    "degenerate_middle",
    "inside_simplex",
    "is_useless",
    "opens_hole",
]

_TWO_PI = 2.0 * math.pi
INSIDE_MARGIN = math.radians(1.0)
DEGENERATE_TOL = math.radians(3.0)


def inside_simplex(b: Bearings, q: int, i: int, j: int, k: int, tol: float = 0.0) -> bool:
    """q measures theta_ij + theta_jk + theta_ki = 2 pi (8.1.3): it lies inside {i, j, k}.

    The three unsigned angles sum to 2 pi exactly when none of the three wedges between the
    bearings (in angular order) exceeds pi; each must stay INSIDE_MARGIN + tol short of it."""
    a = sorted(b[q][x] % _TWO_PI for x in (i, j, k))
    wedges = (a[1] - a[0], a[2] - a[1], _TWO_PI - (a[2] - a[0]))
    return max(wedges) < math.pi - INSIDE_MARGIN - tol


def degenerate_middle(b: Bearings, q: int, i: int, k: int, tol: float = 0.0) -> bool:
    """q measures pi between i and k, which see each other: the middle of a degenerate 2-simplex."""
    return k in b[i] and abs(ccw_angle(b[q][i], b[q][k]) - math.pi) < DEGENERATE_TOL + tol


def is_useless(b: Bearings, q: int, tol: float = 0.0) -> bool:
    """Is q inside a 2-simplex of its neighbours or the middle of a degenerate one?

    Cheap necessary conditions first (q measures it all at once): a degenerate 2-simplex needs
    two neighbours about pi apart, an enclosing one needs every wedge between angularly
    consecutive neighbours short of pi; only then are the neighbours' links looked at."""
    view = b[q]
    if len(view) < 2:
        return False
    order = sorted(view, key=lambda k: view[k] % _TWO_PI)
    ang = [view[k] % _TWO_PI for k in order]
    n, lim = len(order), DEGENERATE_TOL + tol
    for x in range(n):  # pairs about pi apart, each looked at once (ang is sorted)
        for y in range(x + 1, n):
            d = ang[y] - ang[x]
            if d > math.pi + lim:
                break
            if d > math.pi - lim and order[y] in b[order[x]]:
                return True
    if n < 3:
        return False
    widest = max(max(ang[k + 1] - ang[k] for k in range(n - 1)), _TWO_PI - ang[-1] + ang[0])
    if widest >= math.pi - INSIDE_MARGIN - tol:
        return False  # an empty half-plane: no triangle of neighbours can hold q
    near = set(order)
    for x, i in enumerate(order):
        linked = [k for k in order[x + 1 :] if k in b[i]]
        for y, j in enumerate(linked):
            bj = b[j]
            for k in linked[y + 1 :]:
                if k in bj and k in near and inside_simplex(b, q, i, j, k, tol):
                    return True
    return False


class Without(Mapping[int, Mapping[int, float]]):
    """The bearings `b` as they read once slot `gone` has left (None: no slot left), with
    `fresh` views (new perceptions of some slots) in place of their old ones."""

    def __init__(self, b: Bearings, gone: int | None, fresh: Bearings | None = None) -> None:
        self._b, self._gone, self._fresh = b, gone, fresh or {}
        self._cache: dict[int, dict[int, float]] = {}

    def __getitem__(self, s: int) -> Mapping[int, float]:
        if s == self._gone:
            raise KeyError(s)
        view = self._cache.get(s)
        if view is None:
            src = self._fresh.get(s, self._b[s])
            view = self._cache[s] = {n: x for n, x in src.items() if n != self._gone and n in self._b}
        return view

    def __iter__(self) -> Iterator[int]:
        return (s for s in self._b if s != self._gone)

    def __len__(self) -> int:
        return len(self._b) - (self._gone in self._b)


def _wedges(b: Bearings, x: int, tol: float) -> list[tuple[float, float]]:
    """(start bearing, width) of every empty wedge around x."""
    out = []
    for g in angular_gaps(b, x, tol):
        start = 0.0 if g.start is None else b[x][g.start]
        out.append((start % _TWO_PI, g.width))
    return out


def _within(wedge: tuple[float, float], cover: list[tuple[float, float]], tol: float) -> bool:
    """Is the wedge (start, width) inside the union of the `cover` wedges, up to tol?"""
    start, width = wedge
    spans = []
    for s, w in cover:
        rel = (s - start) % _TWO_PI
        spans += [(rel, rel + w), (rel - _TWO_PI, rel - _TWO_PI + w)]
    pos = 0.0
    while pos < width - tol:
        reach = max((hi for lo, hi in spans if lo <= pos + tol), default=-math.inf)
        if reach <= pos:
            return False
        pos = reach
    return True


def opens_hole(before: Bearings, after: Bearings, near: Iterable[int], tol: float) -> bool:
    """Would going from `before` to `after` (a slot gone, or moved) open a hole around the slots
    `near`? True if some edge among them has a side without a 2-simplex that had one (a new
    link must have both), some of them sees an empty wedge it did not, or they are no longer
    connected among themselves."""
    ns = sorted(n for n in near if n in after)
    members = set(ns)
    for x in ns:
        for y in after[x]:
            if y not in members or x > y:
                continue
            was = set(uncovered_sides(before, x, y, tol)) if y in before[x] else set()  # new link: none
            if not set(uncovered_sides(after, x, y, tol)) <= was:
                return True
        cover = _wedges(before, x, tol)
        if any(not _within(w, cover, tol) for w in _wedges(after, x, tol)):
            return True
    if ns:  # still one piece among themselves
        seen, stack = {ns[0]}, [ns[0]]
        while stack:
            x = stack.pop()
            for y in after[x]:
                if y in members and y not in seen:
                    seen.add(y)
                    stack.append(y)
        if seen != members:
            return True
    return False


class RedundancyTracker:
    """Keeps the useless-robot candidates up to date from the slots whose neighbourhood changed,
    so finding them costs per cycle what changed, not what the swarm holds."""

    def __init__(self, tol: float = 0.0) -> None:
        self.tol = tol
        self._dirty: set[int] = set()
        self._useless: set[int] = set()

    def touch(self, b: Bearings, slots: Iterable[int]) -> None:
        """These slots' views changed: they and their neighbours are tested again."""
        for s in slots:
            if s in b:
                self._dirty.add(s)
                self._dirty.update(b[s])

    def forget(self, s: int) -> None:
        self._useless.discard(s)
        self._dirty.discard(s)

    def reject(self, s: int) -> None:
        """s may not go now (its removal would open a hole); tested again once it changes."""
        self._useless.discard(s)

    def candidates(self, b: Bearings, keep: set[int]) -> list[int]:
        """Useless slots (sorted), re-testing the changed ones; slots in `keep` never are."""
        for s in self._dirty:
            if s in b and s not in keep and is_useless(b, s, self.tol):
                self._useless.add(s)
            else:
                self._useless.discard(s)
        self._dirty.clear()
        return sorted(self._useless)
