"""A lower bound on the robots a floor of corridors needs, from the medial axis of its free space.

The area bound of chapter 5 charges a corridor by its area, but a corridor narrower than r_v
needs a single file whatever its width. The argument: the robots and base stations form a
network whose links are at most r_v long, every link a clear line of sight, and every point of
the floor lies within r_v of a robot. In a corridor narrower than r_v the network has to run
along the corridor to within r_v of where it ends (a dead end, or the mouth of a room that the
network may enter from elsewhere), so it spans the corridor's axis less r_v at each end; a link
spans at most r_v of it, so N >= L / r_v, L being the total length of the corridors' axes each
pruned by r_v at its ends. A loop made only of corridors can be left open by at most 2 r_v,
which this does not subtract (a ring corridor is overcounted by at most two robots).

The axis is the medial axis of the free cells, kept where a robot's centre can get to and where
the floor is narrower than r_v (clearance below r_v / 2); rooms wider than that count nothing
here (the area bound charges them). Pruning takes cells off the ends one layer at a time; a
dead end's axis forks into spurs toward its corners (at most r_v / 2 cells long, the corridor
being narrower than r_v) that go first, so 1.5 r_v of layers are taken. Its length is its cell
count times the cell size, which undercounts diagonal runs, so the bound stays a lower bound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

__all__ = ["CorridorBound", "corridor_bound"]


@dataclass(frozen=True)
class CorridorBound:
    """The corridor bound and what it was made of."""

    robots: int  # N >= L / r_v
    axis_length: float  # m of corridor axis kept after pruning (L)
    corridor_length: float  # m of corridor axis before pruning


_AROUND = ((-1, -1), (-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1))  # the 8-ring in order


def _ends(axis: np.ndarray) -> np.ndarray:
    """Cells of the axis at a free end: at most two neighbours, and those two side by side (so
    the cell hangs off the axis, and taking it off disconnects nothing)."""
    p = np.pad(axis, 1)
    rows, cols = axis.shape
    ring = [p[1 + di : 1 + di + rows, 1 + dj : 1 + dj + cols] for di, dj in _AROUND]
    degree = np.zeros(axis.shape, dtype=np.uint8)
    runs = np.zeros(axis.shape, dtype=np.uint8)  # groups of neighbours
    for k in range(8):
        degree += ring[k]
        runs += ring[k] & ~ring[k - 1]
    return axis & (degree <= 2) & (runs <= 1)


def _prune(axis: np.ndarray, rounds: int) -> np.ndarray:
    """The axis with `rounds` cells taken off every free end, one layer a round: each branch
    that ends loses that many cells, a closed loop none. (Worked on the axis's bounding box:
    cells outside it have no axis neighbour.)"""
    out = axis.copy()
    rows, cols = np.nonzero(axis)
    if not len(rows):
        return out
    box = out[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]  # a view into out
    for _ in range(rounds):
        ends = _ends(box)
        if not ends.any():
            break
        box &= ~ends
    return out


def corridor_bound(
    free: np.ndarray, clearance: np.ndarray, reach: np.ndarray, resolution: float, visibility: float
) -> CorridorBound:
    """The corridor bound of a grid floor: `free` its free cells, `clearance` (m) each cell
    centre's distance to the nearest obstacle cell, `reach` the cells a robot's centre gets to."""
    from skimage.morphology import medial_axis, thin

    labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
    kept = np.isin(labels, np.unique(labels[reach & (labels > 0)]))
    axis = np.asarray(thin(medial_axis(kept, rng=0)), dtype=bool)  # one cell wide: no 3-cell loops
    corridor = axis & reach & (clearance < visibility / 2.0)
    # the axis of a dead end forks into spurs toward its corners, up to r_v / 2 cells long, that
    # go first: 1.5 r_v of rounds take at least r_v off the axis itself
    pruned = _prune(corridor, math.ceil(1.5 * visibility / resolution))
    length = float(pruned.sum()) * resolution
    return CorridorBound(
        robots=math.ceil(length / visibility - 1e-9),
        axis_length=length,
        corridor_length=float(corridor.sum()) * resolution,
    )
