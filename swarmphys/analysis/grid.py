"""A ground-truth check of a run on a ROS occupancy map, read from the map's image and YAML alone.

The map importer turns the grid into polygons; this module never sees them. It reads the grid
the map_server way (occupancy p = (255 - grey) / 255, or grey / 255 with `negate`; a cell is
free when p < free_thresh, in `raw` mode when the grey value, a percentage, is below
100 * free_thresh) and treats every cell that is not free (occupied or unknown) as a square
obstacle, as a navigation stack does; so is everything outside the image. On that grid it
measures:

- how far each robot centre is from the nearest obstacle cell (exactly: the distance from a
  point to a union of squares), and whether it stands on one;
- the reachable free cells: cell centres whose clearance is at least R, 8-connected to the cell
  of a base station (where a robot's centre can be and get to);
- the coverage of those cells: a cell is covered when a robot lies within r_v and the straight
  line between them crosses no obstacle cell (sampled every quarter of a cell).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

__all__ = [
    "Grid",
    "GridCheck",
    "cell_clearance",
    "grid_check",
    "grid_coverage",
    "reachable",
    "read_grid",
    "wall_gaps",
]

_EIGHT = np.ones((3, 3), dtype=bool)
_LOS_STEP = 0.25  # cells between the samples of a line of sight
_CANDIDATES = 16  # nearest wall-cell centres whose squares a point's gap is measured to


@dataclass(frozen=True)
class Grid:
    """An occupancy grid: which cells are obstacles (occupied or unknown), and where they lie."""

    blocked: np.ndarray  # (rows, cols) bool, row 0 at the top of the image
    resolution: float  # m per cell
    origin: tuple[float, float, float]  # map pose (x, y, yaw) of the bottom-left cell's corner

    def to_cells(self, points: Any) -> np.ndarray:
        """(n, 2) fractional (row, col) of map points; cell (i, j) spans [i - 0.5, i + 0.5]."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = p[:, 0] - ox, p[:, 1] - oy
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        rows = self.blocked.shape[0]
        return np.column_stack([rows - ly / self.resolution - 0.5, lx / self.resolution - 0.5])

    def to_map(self, cells: Any) -> np.ndarray:
        """(n, 2) map coordinates of (row, col) positions."""
        rc = np.asarray(cells, dtype=float).reshape(-1, 2)
        rows = self.blocked.shape[0]
        lx, ly = (rc[:, 1] + 0.5) * self.resolution, (rows - rc[:, 0] - 0.5) * self.resolution
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack([ox + c * lx - s * ly, oy + s * lx + c * ly])

    def is_blocked(self, cells: np.ndarray) -> np.ndarray:
        """(n,) bool: the cell holding each fractional (row, col) is an obstacle or off the image."""
        ij = np.floor(np.asarray(cells, dtype=float) + 0.5).astype(np.int64)
        rows, cols = self.blocked.shape
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < rows) & (ij[:, 1] >= 0) & (ij[:, 1] < cols)
        out = np.ones(len(ij), dtype=bool)
        out[inside] = self.blocked[ij[inside, 0], ij[inside, 1]]
        return out


def read_grid(path: str | os.PathLike[str], free_thresh: float | None = None) -> Grid:
    """The grid of a map_server YAML file and its image (free_thresh overrides the YAML's)."""
    from swarmphys.extras import require

    require("maps", f"reading the ROS map {path}")
    import yaml
    from PIL import Image

    path = Path(path)
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    image = Path(data["image"]) if os.path.isabs(data["image"]) else path.parent / data["image"]
    with Image.open(image) as im:
        grey = np.asarray(im.convert("L") if im.mode not in ("L", "I;16", "I") else im, dtype=float)
    if grey.max() > 255:  # 16-bit
        grey = grey * 255.0 / 65535.0
    thresh = float(data.get("free_thresh", 0.196) if free_thresh is None else free_thresh)
    if data.get("negate", 0):
        grey = 255.0 - grey
    raw = data.get("mode", "trinary") == "raw"  # raw: the grey value is the occupancy in percent
    free = grey < 100.0 * thresh if raw else (255.0 - grey) / 255.0 < thresh
    ox, oy, yaw = (float(v) for v in data["origin"])
    return Grid(~free, float(data["resolution"]), (ox, oy, yaw))


def _axis_gaps(blocked: np.ndarray) -> np.ndarray:
    """Cells from each cell's centre to the nearest obstacle cell in the same row or column,
    along the axis, minus half a cell (the distance to that square's near edge)."""
    rows, cols = blocked.shape
    out = np.full(blocked.shape, np.inf)
    for axis, n in ((1, cols), (0, rows)):
        idx = np.arange(n, dtype=float)
        shape = (1, n) if axis == 1 else (n, 1)
        at = np.broadcast_to(idx.reshape(shape), blocked.shape)
        last = np.maximum.accumulate(np.where(blocked, at, -np.inf), axis=axis)
        flipped = np.flip(np.where(blocked, at, np.inf), axis=axis)
        nxt = np.flip(np.minimum.accumulate(flipped, axis=axis), axis=axis)
        near = np.minimum(at - last, nxt - at)
        out = np.minimum(out, near)
    return out - 0.5


def cell_clearance(grid: Grid) -> np.ndarray:
    """Exact distance (m) from each cell's centre to the nearest obstacle cell (0 on obstacles).

    The nearest point of a union of squares to a cell centre is a square's corner, or the foot
    on an edge of a square in the same row or column: the first from a distance transform on
    the lattice of half cells (corners and centres), the second along the rows and columns."""
    b = np.pad(grid.blocked, 1, constant_values=True)  # outside the image: obstacles
    rows, cols = b.shape
    corners = np.zeros((rows + 1, cols + 1), dtype=bool)  # a corner of an obstacle cell
    corners[:-1, :-1] |= b
    corners[1:, :-1] |= b
    corners[:-1, 1:] |= b
    corners[1:, 1:] |= b
    fine = np.ones((2 * rows + 1, 2 * cols + 1), dtype=bool)
    fine[0::2, 0::2] = ~corners  # distance_transform_edt measures to the zeros
    to_corner = np.asarray(ndimage.distance_transform_edt(fine))[1::2, 1::2] / 2.0
    d = np.minimum(to_corner, _axis_gaps(b))
    return np.where(b, 0.0, d)[1:-1, 1:-1] * grid.resolution


def wall_gaps(grid: Grid, points: Any, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """For each point: its distance (m) to the nearest obstacle cell, capped at `reach`, and
    whether it stands on one (an obstacle cell or off the image; distance 0)."""
    rc = np.asarray(grid.to_cells(points))
    on = grid.is_blocked(rc)
    gaps = np.where(on, 0.0, reach)
    if not len(rc):
        return gaps, on
    b = np.pad(grid.blocked, 1, constant_values=True)
    edge = b & ndimage.binary_dilation(~b, structure=_EIGHT)  # obstacle cells beside a free one
    cells = np.argwhere(edge).astype(float) - 1.0
    # the nearest square is among the squares whose centres are nearest (within 0.71 cell of the
    # nearest centre's distance): 16 candidates hold them wherever a gap is below `reach`
    away = np.flatnonzero(~on)
    k = min(_CANDIDATES, len(cells))
    _, idx = cKDTree(cells).query(rc[away], k=k, distance_upper_bound=reach / grid.resolution + 2.0)
    idx = np.asarray(idx).reshape(len(away), k)
    found = idx < len(cells)
    near = cells[np.where(found, idx, 0)]
    dd = np.maximum(np.abs(near - rc[away][:, None, :]) - 0.5, 0.0)
    d = np.where(found, np.hypot(dd[..., 0], dd[..., 1]), np.inf).min(axis=1)
    gaps[away] = np.minimum(reach, d * grid.resolution)
    return gaps, on


def reachable(
    grid: Grid, radius: float, bases: Sequence[tuple[float, float]], clear: np.ndarray | None = None
) -> np.ndarray:
    """Cells where a robot's centre can stand (clearance >= R) and get to from a base station:
    the 8-connected components of such cells that hold a base's cell (or a such cell within two
    cells of it). `clear` is cell_clearance(grid) when already computed."""
    clear = cell_clearance(grid) if clear is None else clear
    ok = clear >= radius - 1e-9
    labels, _ = ndimage.label(ok, structure=_EIGHT)
    keep: set[int] = set()
    rows, cols = ok.shape
    for rc in grid.to_cells(bases):
        i, j = (int(v) for v in np.floor(rc + 0.5))
        win = labels[max(i - 2, 0) : min(i + 3, rows), max(j - 2, 0) : min(j + 3, cols)]
        if win.size and win.max() > 0:
            here = labels[i, j] if 0 <= i < rows and 0 <= j < cols else 0
            keep.add(int(here) if here else int(win[win > 0][0]))
    return np.isin(labels, sorted(keep)) & ok if keep else np.zeros_like(ok)


def grid_coverage(grid: Grid, targets: np.ndarray, robots: Any, visibility: float) -> np.ndarray:
    """(rows, cols) bool: the target cells that some robot sees (within r_v, no obstacle cell
    on the line between them)."""
    seen = np.zeros_like(targets)
    reach = visibility / grid.resolution
    rows, cols = targets.shape
    for r0, c0 in grid.to_cells(robots):
        i0, i1 = max(int(r0 - reach), 0), min(int(r0 + reach) + 2, rows)
        j0, j1 = max(int(c0 - reach), 0), min(int(c0 + reach) + 2, cols)
        if i0 >= i1 or j0 >= j1:
            continue
        ii, jj = np.nonzero(targets[i0:i1, j0:j1] & ~seen[i0:i1, j0:j1])
        ii, jj = ii + i0, jj + j0
        d = np.hypot(ii - r0, jj - c0)
        near = d <= reach
        ii, jj, d = ii[near], jj[near], d[near]
        if not len(ii):
            continue
        n = max(2, math.ceil(float(d.max()) / _LOS_STEP) + 1)
        t = np.linspace(0.0, 1.0, n)[1:]
        pr = r0 + np.outer(ii - r0, t)
        pc = c0 + np.outer(jj - c0, t)
        hit = grid.is_blocked(np.column_stack([pr.ravel(), pc.ravel()])).reshape(pr.shape)
        clear = ~hit.any(axis=1)
        seen[ii[clear], jj[clear]] = True
    return seen


@dataclass(frozen=True)
class GridCheck:
    """A run's robots measured on the raw grid."""

    robots: int
    on_blocked: int  # robot centres on an obstacle cell (or off the image)
    too_close: int  # robot centres closer than R - 1 cell to an obstacle cell
    min_gap: float  # the smallest distance (m) of a robot centre to an obstacle cell
    reachable_cells: int
    reachable_area: float  # m^2
    coverage: float  # share of the reachable free cells seen by a robot

    def as_dict(self) -> dict[str, float | int]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def grid_check(
    grid: Grid,
    robots: Any,
    radius: float,
    visibility: float,
    bases: Sequence[tuple[float, float]],
    targets: np.ndarray | None = None,
) -> GridCheck:
    """The robot centres' distances to obstacle cells and the coverage of the reachable free
    cells (`targets`: reachable(grid, radius, bases) when already computed), on the grid alone."""
    pts = np.asarray(robots, dtype=float).reshape(-1, 2)
    gaps, on = wall_gaps(grid, pts, radius)
    limit = radius - grid.resolution
    targets = reachable(grid, radius, bases) if targets is None else targets
    n = int(targets.sum())
    seen = grid_coverage(grid, targets, pts, visibility)
    return GridCheck(
        robots=len(pts),
        on_blocked=int(on.sum()),
        too_close=int(np.count_nonzero(gaps < limit - 1e-9)),
        min_gap=float(gaps.min()) if len(gaps) else math.inf,
        reachable_cells=n,
        reachable_area=n * grid.resolution**2,
        coverage=float(seen.sum()) / n if n else 1.0,
    )
