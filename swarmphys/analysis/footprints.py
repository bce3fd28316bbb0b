"""Ground truth for steps in which several base stations deploy (8.1.5, 9.4): how close the
bodies of two expansions of one step came, in its two phases.

- The test drives: the simulation runs them one after the other, while a real swarm would run
  them at once. So their whole footprints are compared, timing ignored (the conservative
  check): two drives whose footprints stay more than 2R apart could not have touched, whatever
  their timing. A driver's way back (a rejected or retracted drive) is part of its footprint.
- The pushes run in the same physics steps: there the robots of different pushes (movers,
  and the drivers standing in their new slots) are compared at the same instants.

Only the simulator knows these coordinates; the planner never sees them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

__all__ = ["Footprints"]

Point = tuple[float, float]


class Footprints:
    """Per step: the robots of each expansion, by the base station that deployed it; at the
    end of a step of two or more expansions, the smallest gap (centre distance - 2R) between
    the footprints of two test drives, and between the robots of two pushes at one instant."""

    def __init__(self, position: Callable[[int], Point], radius: float) -> None:
        self._position = position
        self._radius = radius
        self._owner: dict[int, int] = {}  # robot id -> base slot of its expansion this phase
        self._points: dict[int, list[Point]] = {}  # base -> drive footprint (test-drive phase)
        self._pushing = False
        self._drive_gap = math.inf
        self._push_gap = math.inf
        self.drive_gaps: list[float] = []  # per step of two or more expansions
        self.push_gaps: list[float] = []  # per step of two or more pushes

    def own(self, rid: int, base: int) -> None:
        """Robot rid moves (or stands) for the expansion deployed from `base`; its place counts."""
        self._owner[rid] = base
        self._points.setdefault(base, []).append(self._position(rid))

    def sample(self, moving: Iterable[int]) -> None:
        """After a physics step: where the moving robots of the test drives are, or how close
        the robots of two pushes are now."""
        if not self._pushing:
            for rid in moving:
                base = self._owner.get(rid)
                if base is not None:
                    self._points[base].append(self._position(rid))
            return
        groups: dict[int, list[Point]] = {}
        for rid, base in self._owner.items():
            groups.setdefault(base, []).append(self._position(rid))
        self._push_gap = min(
            self._push_gap, _closest([np.array(g) for g in groups.values()]) - 2 * self._radius
        )

    def pushes(self) -> None:
        """The test drives are over (their footprints are compared); the pushes begin."""
        groups = [np.array(p, dtype=float) for _, p in sorted(self._points.items())]
        self._drive_gap = _closest(groups, tree=True) - 2.0 * self._radius
        self._owner.clear()
        self._points.clear()
        self._pushing = True

    def end(self, expansions: int) -> None:
        """The end of a step of `expansions` expansions."""
        if not self._pushing:
            self.pushes()
        self.sample(())  # where the pushes ended (and the robots of a step without physics steps)
        if expansions >= 2:
            self.drive_gaps.append(self._drive_gap)
        if len(self._points) >= 2:
            self.push_gaps.append(self._push_gap)
        self._owner.clear()
        self._points.clear()
        self._pushing = False
        self._drive_gap = self._push_gap = math.inf

    def figures(self) -> dict[str, float | int | None]:
        """The smallest drive and push gaps over the steps of two or more expansions (None:
        there was none), and how many of those steps had a gap below 0 (bodies that could
        have touched; a contact in the physics is a gap of minus the slop, 0.02 R)."""

        def low(gaps: list[float]) -> float | None:
            return round(min(gaps), 4) if gaps else None

        return {
            "drive_gap_min": low(self.drive_gaps),
            "drive_contacts": sum(g < 0.0 for g in self.drive_gaps),
            "push_gap_min": low(self.push_gaps),
            "push_contacts": sum(g < 0.0 for g in self.push_gaps),
        }


def _closest(groups: list[np.ndarray], tree: bool = False) -> float:
    """The smallest distance between points of two different groups (inf with fewer than two)."""
    best = math.inf
    for k, a in enumerate(groups):
        near = cKDTree(a) if tree else None
        for b in groups[k + 1 :]:
            d = near.query(b)[0] if near is not None else cdist(a, b)
            best = min(best, float(np.min(d)))
    return best
