"""Regions of a square cell grid as polygons and back: outlines traced on the cell edges
(marching squares) and an exact even-odd fill of cell centres. Coordinates are (row, col) with
cell centres at integer values.
"""

from __future__ import annotations

import numpy as np
from shapely.geometry import Polygon

__all__ = ["outline", "rasterise", "shoelace"]


def shoelace(ring: np.ndarray) -> float:
    """Signed area of a closed ring given as an (n, 2) array (last vertex not repeated)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def outline(region: np.ndarray) -> list[np.ndarray]:
    """Closed outlines (row, col) of a 4-connected region on the pixel edges, the outer one first."""
    from skimage import measure

    contours = measure.find_contours(np.pad(region.astype(float), 1), 0.5, fully_connected="low")
    rings = [c[:-1] - 1.0 for c in contours if len(c) >= 4]
    areas = [abs(shoelace(r)) for r in rings]
    order = np.argsort(areas)[::-1]
    return [rings[k] for k in order]


def rasterise(poly: Polygon, shape: tuple[int, int]) -> np.ndarray:
    """Cells whose centre lies inside poly (coordinates in (row, col) space): an even-odd scanline
    fill over all rings at once, exact for cell centres."""
    rows, cols = shape
    segs = []
    for ring in (poly.exterior, *poly.interiors):
        c = np.asarray(ring.coords)
        segs.append(np.hstack([c[:-1], c[1:]]))
    e = np.vstack(segs)
    r0, c0, r1, c1 = e[:, 0], e[:, 1], e[:, 2], e[:, 3]
    lo, hi = np.minimum(r0, r1), np.maximum(r0, r1)
    first = np.clip(np.ceil(lo), 0, rows).astype(np.int64)  # scan rows r with lo <= r < hi
    last = np.clip(np.ceil(hi), 0, rows).astype(np.int64)
    count = np.maximum(last - first, 0)
    edge = np.repeat(np.arange(len(e)), count)
    row = first[edge] + (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count))
    t = (row - r0[edge]) / (r1[edge] - r0[edge])
    x = c0[edge] + t * (c1[edge] - c0[edge])
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    start = np.clip(np.ceil(x[0::2]), 0, cols).astype(np.int64)  # cells with x_in <= col < x_out
    stop = np.clip(np.ceil(x[1::2]), 0, cols).astype(np.int64)
    diff = np.zeros((rows, cols + 1), dtype=np.int32)
    np.add.at(diff, (row[0::2], start), 1)
    np.add.at(diff, (row[0::2], stop), -1)
    return np.cumsum(diff, axis=1)[:, :cols] > 0
