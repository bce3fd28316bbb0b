"""From free cells to a floor polygon: clearance, despeckling on request, the medial axis and
its necks (narrow passages), and a conservative simplification to about R that keeps every
narrow passage open and every obstacle.

The outline is simplified with every traced vertex near a narrow passage pinned, and eight
vertices of every ring (round pillars stay round); the result must hold no wall cell's centre
and connect the regions robot centres can reach as before (`passability_faults`), else the
vertices around the faults are pinned too and the simplification runs again.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy import ndimage
from scipy.spatial import cKDTree
from shapely.geometry import Polygon

from swarmphys.analysis.cells import rasterise
from swarmphys.scenario.maps.passability import EIGHT, passability_faults

__all__ = ["clearance", "despeckle", "narrowest", "simplified", "skeleton"]

_REPAIRS = 12  # rounds of pinning the vertices around faults, per tolerance


def clearance(free: np.ndarray, res: float) -> np.ndarray:
    """Distance (m) from each free cell's centre to the nearest wall cell's edge (0 on walls).

    Cells outside the image count as walls.
    """
    padded = np.pad(free, 1, constant_values=False)
    d = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    return np.where(free, (np.asarray(d) - 0.5) * res, 0.0)


def despeckle(region: np.ndarray, max_cells: float) -> tuple[np.ndarray, list[tuple[float, float, int]]]:
    """region with every enclosed wall island of fewer than max_cells cells made free, and the
    islands made free: (row, col) of each one's middle and its size in cells. Only on request:
    a navigation stack treats every occupied cell as an obstacle, and so does the import."""
    walls, n = ndimage.label(~region, structure=EIGHT)
    if n == 0 or max_cells <= 0:
        return region, []
    sizes = np.bincount(walls.ravel(), minlength=n + 1)
    border = np.unique(np.concatenate([walls[0], walls[-1], walls[:, 0], walls[:, -1]]))
    small = sizes < max_cells
    small[0] = False
    small[border] = False
    labels = np.flatnonzero(small)
    if not len(labels):
        return region, []
    middles = np.asarray(ndimage.center_of_mass(np.ones_like(walls), walls, labels), dtype=float).reshape(
        -1, 2
    )
    removed = [(float(m[0]), float(m[1]), int(sizes[k])) for m, k in zip(middles, labels, strict=True)]
    return region | small[walls], removed


def skeleton(region: np.ndarray) -> np.ndarray:
    """The medial axis of a region of cells (ties broken by a fixed seed: the same map, the same
    polygon)."""
    from skimage.morphology import medial_axis

    return np.asarray(medial_axis(region, rng=0), dtype=bool)


def _necks(skel: np.ndarray, clear: np.ndarray, lo: float, hi: float = math.inf) -> np.ndarray:
    """(k, 2) (row, col) of the necks of the floor with clearance in [lo, hi]: medial-axis cells
    where the clearance has a local minimum along the axis (a passage between wider parts; the
    tips of the axis, in corners, are not necks)."""
    d = np.where(skel, clear, np.inf)
    ring = np.ones((3, 3), dtype=bool)
    ring[1, 1] = False
    lowest = ndimage.minimum_filter(d, footprint=ring, mode="constant", cval=np.inf)
    degree = ndimage.convolve(skel.astype(np.int8), ring.astype(np.int8), mode="constant")
    neck = skel & (degree >= 2) & (clear <= lowest) & (clear >= lo) & (clear <= hi)
    return np.argwhere(neck)


def _chains(rings: list[np.ndarray], pinned: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every ring cut at its pinned vertices into chains (a ring with none is one closed chain):
    the chains' points, which chain each point is on, and which ring each chain is of."""
    points, chain_of, owners = [], [], []
    chains = 0
    for k, (ring, pin) in enumerate(zip(rings, pinned, strict=True)):
        idx = np.flatnonzero(pin)
        start = int(idx[0]) if idx.size else 0
        closed = np.roll(ring, -start, axis=0)
        closed = np.vstack([closed, closed[:1]])
        cuts = np.append(idx - start, len(ring)) if idx.size else np.array([0, len(ring)])
        lengths = np.diff(cuts) + 1  # each chain runs from its cut to the next, both included
        first = np.repeat(cuts[:-1], lengths)
        step = np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        points.append(closed[first + step])
        chain_of.append(chains + np.repeat(np.arange(len(lengths)), lengths))
        owners.append(np.full(len(lengths), k))
        chains += len(lengths)
    return np.vstack(points), np.concatenate(chain_of), np.concatenate(owners)


def _simplify(rings: list[np.ndarray], pinned: list[np.ndarray], tol: float) -> Polygon:
    """Douglas-Peucker (topology preserving, over all rings at once) that keeps pinned vertices:
    the rings are cut at them into chains, whose ends the simplification never moves."""
    points, chain_of, owners = _chains(rings, pinned)
    lines = np.asarray(shapely.linestrings(points, indices=chain_of), dtype=object)  # one per chain
    simple = shapely.simplify(shapely.multilinestrings(lines), tol, preserve_topology=True)
    parts = shapely.get_parts(simple)
    if len(parts) != len(lines):  # pragma: no cover - GEOS keeps one part per input line
        raise RuntimeError("simplification changed the number of chains")
    counts = shapely.get_num_coordinates(parts)
    coords = shapely.get_coordinates(parts)
    last = np.zeros(len(coords), dtype=bool)
    last[np.cumsum(counts) - 1] = True  # a chain's last point is the next chain's first
    per_ring = np.bincount(np.repeat(owners, counts - 1), minlength=len(rings))
    kept = np.split(coords[~last], np.cumsum(per_ring)[:-1])
    shells = [_drop_collinear(ring) for ring in kept]
    outer, holes = shells[0], [h for h in shells[1:] if len(h) >= 3]
    return Polygon(outer, holes)


def _drop_collinear(ring: np.ndarray) -> np.ndarray:
    """The ring without vertices that lie on the line through their neighbours (same shape)."""
    prev, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
    cross = (ring[:, 0] - prev[:, 0]) * (nxt[:, 1] - prev[:, 1]) - (ring[:, 1] - prev[:, 1]) * (
        nxt[:, 0] - prev[:, 0]
    )
    keep = np.abs(cross) > 1e-9
    return ring[keep] if keep.sum() >= 3 else ring


def narrowest(skel: np.ndarray, clear: np.ndarray, radius: float) -> tuple[float, tuple[int, int]] | None:
    """The narrowest passage robots fit through (the neck of smallest clearance >= R): its width
    and its cell."""
    necks = _necks(skel, clear, radius)
    if not len(necks):
        return None
    k = int(np.argmin(clear[necks[:, 0], necks[:, 1]]))
    r, c = necks[k]
    return 2.0 * float(clear[r, c]), (int(r), int(c))


def _pin(tree: cKDTree, pinned: np.ndarray, cells: np.ndarray, reach: np.ndarray, res: float) -> None:
    """Mark the traced vertices within reach (m, per cell) of the given cells (row, col)."""
    if not len(cells):
        return
    hits = tree.query_ball_point(cells.astype(float), reach / res + 2.0)
    flat = [i for h in hits for i in h]
    pinned[np.asarray(flat, dtype=np.int64)] = True


def _pin_round(rings: list[np.ndarray], pinned: np.ndarray) -> None:
    """Pin, on every ring, the vertex farthest out in each of eight directions 45 degrees apart:
    a round pillar keeps at least eight vertices (a polygon, not a triangle or a square)."""
    angles = np.arange(8) * (math.pi / 4.0)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    start = 0
    for ring in rings:
        pinned[start + np.argmax(ring @ dirs.T, axis=0)] = True
        start += len(ring)


def simplified(
    rings: list[np.ndarray],
    region: np.ndarray,
    skel: np.ndarray,
    clear: np.ndarray,
    radius: float,
    tol: float,
    res: float,
) -> tuple[Polygon, int] | None:
    """The outline simplified to tol with the vertices around narrow passages pinned, and how
    many were pinned; None when no valid polygon with the same passability was found.

    The simplified floor must hold no wall cell's centre (the free space reaches into no
    occupied or unknown cell by more than half a cell, and no obstacle is lost) and connect
    the cells robot centres can reach as the map does; where it does not, the traced vertices
    around the fault are pinned and it is simplified again."""
    tree = cKDTree(np.vstack(rings))
    offsets = np.cumsum([0] + [len(r) for r in rings])
    before = clear >= radius
    robot_cells = math.pi * radius * radius / (res * res)
    # pin the vertices around every passage a move of tol could close
    necks = _necks(skel, clear, radius, radius + tol + res)
    pinned = np.zeros(int(offsets[-1]), dtype=bool)
    _pin(tree, pinned, necks, clear[necks[:, 0], necks[:, 1]], res)
    _pin_round(rings, pinned)
    for _ in range(_REPAIRS):  # then pin around whatever the checks still find
        candidate = _simplify(rings, np.split(pinned, offsets[1:-1]), tol / res)
        if not candidate.is_valid:
            return None
        inside = rasterise(candidate, region.shape)
        intrusions = np.argwhere(inside & ~region)  # wall cells whose centre the floor holds
        faults = passability_faults(before, clearance(inside, res) >= radius, robot_cells)
        if not faults.any() and not len(intrusions):
            return candidate, int(pinned.sum())
        cells = np.argwhere(faults)
        _pin(tree, pinned, cells, np.full(len(cells), radius + tol), res)
        _pin(tree, pinned, intrusions, np.full(len(intrusions), tol + res), res)
    return None
