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

from swarmphys.analysis.metrics import free_space
from swarmphys.scenario.spec import Scenario

__all__ = ["MIN_EDGE_FRACTION", "VoronoiCell", "hexagonality", "network_hexagonality", "voronoi_cells"]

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


def _unclipped(
    free: Polygon | MultiPolygon, pts: np.ndarray, min_edge_fraction: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unclipped cells of two or more robots: polygons, side counts and whether each lies
    entirely inside (prepared) free space.

    Four far points around the floor close every region, so each robot's region is a finite
    convex polygon.
    """
    minx, miny, maxx, maxy = free.bounds
    span = 10.0 * max(maxx - minx, maxy - miny, 1.0)
    cx, cy = (minx + maxx) / 2, (miny + maxy) / 2
    far = np.array(
        [[cx - span, cy - span], [cx + span, cy - span], [cx + span, cy + span], [cx - span, cy + span]]
    )
    vor = Voronoi(np.vstack([pts, far]))
    min_edge = min_edge_fraction * _spacing(pts)
    # every cell at once (shapely's vectorised functions): the vertices of all regions in one
    # array, a region index per vertex
    regions = [vor.regions[vor.point_region[i]] for i in range(len(pts))]
    sizes = np.array([len(r) for r in regions])
    verts = vor.vertices[np.concatenate(regions)]
    owner = np.repeat(np.arange(len(pts)), sizes)
    starts = np.cumsum(sizes) - sizes
    nxt = np.arange(len(verts)) + 1
    nxt[starts + sizes - 1] = starts  # each region's last vertex joins its first
    edge = np.linalg.norm(verts[nxt] - verts, axis=1)
    sides = np.bincount(owner, weights=edge > min_edge, minlength=len(pts)).astype(int)
    polys = np.asarray(shapely.polygons(shapely.linearrings(verts, indices=owner)), dtype=object)
    interior = np.asarray(shapely.contains(free, polys), dtype=bool)
    return polys, sides, interior


def voronoi_cells(
    scn: Scenario, positions: Any, min_edge_fraction: float = MIN_EDGE_FRACTION
) -> list[VoronoiCell]:
    """One cell per robot position (rows of `positions`), clipped to the floor's free space: the
    robot's (finite, convex) Voronoi region intersected with free space."""
    pts = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return []
    free = free_space(scn)
    shapely.prepare(free)
    if len(pts) == 1:
        return [VoronoiCell(0, free, 0, False)]
    polys, sides, interior = _unclipped(free, pts, min_edge_fraction)
    clipped = np.asarray(shapely.intersection(polys, free), dtype=object)
    areal = np.isin(shapely.get_type_id(clipped), (3, 6))  # Polygon, MultiPolygon
    cells = []
    for i in range(len(pts)):
        # a sliver meeting free space only in a line or a point is an empty cell
        cell = clipped[i] if areal[i] else Polygon()
        cells.append(VoronoiCell(i, cell, int(sides[i]), bool(interior[i])))
    return cells


def network_hexagonality(
    scn: Scenario,
    positions: Any,
    free: Polygon | MultiPolygon | None = None,
    min_edge_fraction: float = MIN_EDGE_FRACTION,
) -> float | None:
    """hexagonality(voronoi_cells(scn, positions)), without clipping the cells to free space
    (only pictures need the clipped cells); `free` is the scenario's free space if at hand."""
    pts = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(pts) < 2:  # a lone robot's cell is the floor, which walls cut: not interior
        return None
    free = free_space(scn) if free is None else free
    shapely.prepare(free)
    _, sides, interior = _unclipped(free, pts, min_edge_fraction)
    if not interior.any():
        return None
    return int(np.count_nonzero(sides[interior] == 6)) / int(np.count_nonzero(interior))


def hexagonality(cells: list[VoronoiCell]) -> float | None:
    """Share of interior cells with six sides (None when no cell is interior)."""
    inner = [c for c in cells if c.interior]
    if not inner:
        return None
    return sum(1 for c in inner if c.sides == 6) / len(inner)
