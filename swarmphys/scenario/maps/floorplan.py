"""A read map turned into a floor: the free region holding the base station, traced on the cell
edges (marching squares), simplified to about R and put in the map frame, with a report.

Polygonising keeps the free region that holds the base station (4-connected cells), keeps every
occupied or unknown island as an obstacle however small (despeckling, on request only, frees
islands under a given size and the report lists them), traces the region's outline, then
simplifies it conservatively: with every vertex near a narrow passage pinned, eight on every
ring, and no wall cell's centre inside the result; a simplification that still fails halves the
tolerance. Coordinates stay in the map frame, so a point read off RViz is a valid base station.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely
from scipy import ndimage
from shapely.geometry import Polygon

from swarmphys.analysis.cells import outline, rasterise
from swarmphys.analysis.corridors import corridor_bound
from swarmphys.scenario.maps.polygons import clearance, despeckle, narrowest, simplified, skeleton
from swarmphys.scenario.maps.read import OccupancyMap
from swarmphys.scenario.maps.report import MapReport
from swarmphys.scenario.values import Point, ScenarioError

__all__ = ["polygonise"]

_NO_CELL = (-1, -1)  # no base given: the import chooses one


def _base_cell(m: OccupancyMap, base: Point | None, clear: np.ndarray, radius: float) -> tuple[int, int]:
    """The cell of a given base station, checked to be free and at least R from a wall."""
    if base is None:
        return _NO_CELL
    r, c = m.to_pixel(base)
    rows, cols = m.free.shape
    ri, ci = round(r), round(c)
    where = f"({base[0]:g}, {base[1]:g})"
    if not (0 <= ri < rows and 0 <= ci < cols):
        raise ScenarioError(m.file, "--base", f"{where} lies outside the map")
    if not m.free[ri, ci]:
        raise ScenarioError(m.file, "--base", f"{where} lies in a wall (an occupied or unknown cell)")
    if clear[ri, ci] < radius:
        raise ScenarioError(
            m.file, "--base", f"{where} is {clear[ri, ci]:.3f} m from a wall, closer than the robot radius R"
        )
    return (ri, ci)


def _kept_region(
    m: OccupancyMap, cell: tuple[int, int], speck_cells: float
) -> tuple[np.ndarray, list[tuple[float, float, int]]]:
    """The free region holding the cell (without one, the largest), with the enclosed wall
    islands under speck_cells cells made free (none when 0), and those islands."""
    labels, n = ndimage.label(m.free)
    if cell == _NO_CELL:
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        sizes[0] = 0
        keep = int(np.argmax(sizes))
    else:
        keep = int(labels[cell])
    return despeckle(labels == keep, speck_cells)


def _widest_spot(m: OccupancyMap, region: np.ndarray, clear: np.ndarray, radius: float) -> Point:
    """The free point farthest from any wall (a chosen base station), on a 0.1 mm grid."""
    top = int(np.argmax(clear))
    cell = (top // region.shape[1], top % region.shape[1])
    if clear[cell] < radius:
        raise ScenarioError(
            m.file, "image", f"no free space a robot fits in: the widest spot leaves {clear[cell]:.3f} m"
        )
    return tuple(round(float(v), 4) for v in m.to_map(np.array([cell]))[0])  # type: ignore[return-value]


def _simplest(
    rings: list[np.ndarray],
    region: np.ndarray,
    skel: np.ndarray,
    clear: np.ndarray,
    radius: float,
    tol: float,
    res: float,
) -> tuple[Polygon, int, float]:
    """The outline simplified at the largest tolerance (tol, halved down to a quarter cell) that
    keeps passability: the polygon, the vertices pinned and the tolerance; else the traced
    outline, every vertex kept, tolerance 0."""
    simple = None
    while simple is None and tol >= res / 4:
        simple = simplified(rings, region, skel, clear, radius, tol, res)
        if simple is None:
            tol /= 2
    if simple is None:
        return Polygon(rings[0], rings[1:]), sum(len(r) for r in rings), 0.0
    return simple[0], simple[1], tol


def polygonise(
    m: OccupancyMap,
    radius: float,
    base: Point | None = None,
    tolerance: float | None = None,
    speck_cells: float = 0.0,
    visibility: float | None = None,
) -> tuple[Polygon, Point, MapReport]:
    """The free region holding the base as a simplified polygon (map frame), the base, a report.

    Without a base, the largest free region is kept and the base is its point farthest from
    any wall. The tolerance defaults to R. Enclosed wall islands under speck_cells cells are
    made free (default none). With a visibility, the report holds the corridor bound.
    """
    res = m.resolution
    chosen = base is None
    if not m.free.any():
        raise ScenarioError(m.file, "image", "no free space: no cell has an occupancy below free_thresh")
    cell = _base_cell(m, base, clearance(m.free, res), radius)
    region, specks = _kept_region(m, cell, speck_cells)
    clear = clearance(region, res)
    if cell == _NO_CELL:
        base = _widest_spot(m, region, clear, radius)
    assert base is not None
    rings = outline(region)
    skel = skeleton(region)
    tol = radius if tolerance is None else tolerance
    poly, n_pinned, tol = _simplest(rings, region, skel, clear, radius, tol, res)
    world = _to_map_polygon(m, poly)
    written = rasterise(poly, region.shape)
    narrow = narrowest(skeleton(written), clearance(written, res), radius)
    narrow_map = narrowest(skel, clear, radius)
    report = MapReport(
        source=m.file,
        area=float(world.area),
        pixel_area=float(region.sum()) * res * res,
        obstacles=len(world.interiors),
        vertices=len(world.exterior.coords) - 1 + sum(len(h.coords) - 1 for h in world.interiors),
        vertices_traced=sum(len(r) for r in rings),
        speck_cells=float(speck_cells),
        despeckled=tuple((*_point(m, (r, c)), n * res * res) for r, c, n in specks),
        bound_corridor=_corridors(region, clear, radius, res, visibility, base, m),
        tolerance=tol,
        pinned=n_pinned,
        bound_area=0,
        narrowest=narrow[0] if narrow else None,
        narrowest_at=_point(m, narrow[1]) if narrow else None,
        narrowest_map=narrow_map[0] if narrow_map else None,
        base=(float(base[0]), float(base[1])),
        base_chosen=chosen,
        warnings=m.warnings,
    )
    return world, report.base, report


def _corridors(
    region: np.ndarray,
    clear: np.ndarray,
    radius: float,
    res: float,
    r_v: float | None,
    base: Point,
    m: OccupancyMap,
) -> int:
    """The corridor bound of the kept region (analysis/corridors.py), 0 without a visibility."""
    if r_v is None:
        return 0
    labels, _ = ndimage.label(clear >= radius, structure=np.ones((3, 3), dtype=bool))
    r, c = (round(v) for v in m.to_pixel(base))
    reach = labels == labels[r, c] if labels[r, c] else clear >= radius
    return corridor_bound(region, clear, reach, res, r_v).robots


def _point(m: OccupancyMap, cell: tuple[float, float]) -> Point:
    x, y = m.to_map(np.array([cell]))[0]
    return (float(x), float(y))


def _to_map_polygon(m: OccupancyMap, poly: Polygon) -> Polygon:
    """The polygon of (row, col) positions in the map frame, snapped to a 0.1 mm grid."""

    def conv(coords: Any) -> np.ndarray:
        return m.to_map(np.asarray(coords)[:-1])

    out = Polygon(conv(poly.exterior.coords), [conv(h.coords) for h in poly.interiors])
    # 0.1 mm grid: short decimals in the file, and set_precision keeps the polygon valid
    snapped = shapely.set_precision(out, 1e-4)
    if isinstance(snapped, Polygon) and snapped.is_valid and not snapped.is_empty:
        return snapped
    return out  # pragma: no cover - snapping a valid polygon keeps it valid
