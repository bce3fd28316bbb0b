"""Voronoi partition of a final network, clipped to free space (Figs. 8.8, 9.3b), and its
hexagonality: how close the packing is to the hexagonal lattice the coverage policy aims at (7.3.1).

Ground truth only (true positions and the floor plan); no algorithm uses it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from scipy.spatial import Voronoi, cKDTree
from shapely.geometry import MultiPolygon, Polygon

from .metrics import free_space
from .scenario import Scenario

__all__ = ["MIN_EDGE_FRACTION", "VoronoiCell", "hexagonality", "voronoi_cells"]

# A Voronoi edge shorter than this fraction of the median nearest-neighbour spacing is not
# counted as a side: a slightly perturbed hexagonal lattice has cells with one or two tiny extra
# edges, which would otherwise turn a visibly hexagonal cell into a heptagon. In a perfect
# lattice every edge is spacing / sqrt(3), about 0.58 of the spacing.
MIN_EDGE_FRACTION = 0.1


@dataclass(frozen=True)
class VoronoiCell:
    """The cell of one robot: clipped to free space, its side count and whether it is interior."""

    index: int  # row of the robot in the positions given
    polygon: Polygon | MultiPolygon  # the cell clipped to free space (may be empty)
    sides: int  # edges of the unclipped cell longer than the minimum edge
    interior: bool  # the unclipped cell lies entirely inside free space (no wall cuts it)


def _spacing(pts: np.ndarray) -> float:
    if len(pts) < 2:
        return 1.0
    dist, _ = cKDTree(pts).query(pts, k=2)
    return float(np.median(np.asarray(dist)[:, 1]))


def voronoi_cells(
    scn: Scenario, positions: Any, min_edge_fraction: float = MIN_EDGE_FRACTION
) -> list[VoronoiCell]:
    """One cell per robot position (rows of `positions`), clipped to the floor's free space.

    Four far points around the floor close every region, so each robot's region is a finite
    convex polygon; the cell is that polygon intersected with free space.
    """
    pts = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return []
    free = free_space(scn)
    shapely.prepare(free)
    if len(pts) == 1:
        return [VoronoiCell(0, free, 0, False)]
    minx, miny, maxx, maxy = free.bounds
    span = 10.0 * max(maxx - minx, maxy - miny, 1.0)
    cx, cy = (minx + maxx) / 2, (miny + maxy) / 2
    far = np.array(
        [[cx - span, cy - span], [cx + span, cy - span], [cx + span, cy + span], [cx - span, cy + span]]
    )
    vor = Voronoi(np.vstack([pts, far]))
    min_edge = min_edge_fraction * _spacing(pts)
    cells = []
    for i in range(len(pts)):
        region = vor.regions[vor.point_region[i]]
        verts = vor.vertices[region]
        poly = Polygon(verts)
        edges = np.linalg.norm(verts - np.roll(verts, -1, axis=0), axis=1)
        sides = int(np.count_nonzero(edges > min_edge))
        interior = bool(free.contains(poly))
        clipped = poly.intersection(free)
        if not isinstance(clipped, Polygon | MultiPolygon):  # a sliver meeting free space in a line
            clipped = Polygon()
        cells.append(VoronoiCell(i, clipped, sides, interior))
    return cells


def hexagonality(cells: list[VoronoiCell]) -> float | None:
    """Share of interior cells with six sides (None when no cell is interior)."""
    inner = [c for c in cells if c.interior]
    if not inner:
        return None
    return sum(1 for c in inner if c.sides == 6) / len(inner)
