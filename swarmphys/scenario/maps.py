"""ROS `map_server` occupancy maps (an image plus a YAML file) turned into scenario floors.

Reading follows map_server: `image` relative to the YAML file, `resolution` (m per pixel),
`origin` [x, y, yaw] (the map pose of the bottom-left pixel), `negate`, `occupied_thresh`,
`free_thresh`, `mode` (trinary, scale or raw). A cell is free when its occupancy is below
`free_thresh`; occupied and unknown cells (and anything outside the image) are walls, because a
robot must not be sent where the map knows nothing. Coordinates stay in the map frame, so a
point read off RViz is a valid base station.

Polygonising keeps the free region that holds the base station (4-connected pixels), fills
obstacle specks smaller than a robot, traces the region's outline on the pixel edges (marching
squares), then simplifies it to about R with every vertex near a narrow passage pinned, and
checks that the region robot centres can reach (free space eroded by R) is connected the same
way before and after; a check that fails halves the tolerance.
"""

from __future__ import annotations

import itertools
import math
import os
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from scipy import ndimage
from scipy.spatial import cKDTree
from shapely.geometry import LineString, MultiLineString, Polygon

from swarmphys.analysis.cells import outline, rasterise
from swarmphys.analysis.metrics import area_bound
from swarmphys.scenario.spec import Point, RobotSpec, Scenario, ScenarioError, validate

__all__ = [
    "DEFAULT_RADIUS",
    "DEFAULT_VISIBILITY",
    "MAP_KEYS",
    "MODES",
    "MapImport",
    "MapReport",
    "OccupancyMap",
    "import_map",
    "is_map_file",
    "load_map",
    "polygonise",
    "read_map",
]

DEFAULT_RADIUS = 0.1  # m: a small indoor robot
DEFAULT_VISIBILITY = 2.5  # m
MODES = ("trinary", "scale", "raw")
MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
_DEFAULTS = {"negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}
ROS_UNKNOWN_GREY = 205  # what map_saver writes for unknown cells: occupancy 0.196
_MAP_SUFFIXES = (".yaml", ".yml")


def is_map_file(source: str | os.PathLike[str]) -> bool:
    """A map_server YAML file (by its extension)."""
    return Path(source).suffix.lower() in _MAP_SUFFIXES


# --------------------------------------------------------------------------- reading


@dataclass(frozen=True)
class OccupancyMap:
    """A map read the map_server way: which cells are free, and where the pixels lie."""

    file: str  # the YAML file
    image: Path
    resolution: float  # m per pixel
    origin: tuple[float, float, float]  # map pose (x, y, yaw) of the bottom-left pixel's corner
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str
    free: np.ndarray  # (rows, cols) bool, row 0 at the top of the image
    warnings: tuple[str, ...] = ()

    def to_map(self, rc: np.ndarray) -> np.ndarray:
        """(n, 2) map coordinates of (row, col) positions (pixel centres at integer row, col)."""
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        h = self.free.shape[0]
        local = np.column_stack([(rc[:, 1] + 0.5) * self.resolution, (h - rc[:, 0] - 0.5) * self.resolution])
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack(
            [ox + c * local[:, 0] - s * local[:, 1], oy + s * local[:, 0] + c * local[:, 1]]
        )

    def to_pixel(self, p: Point) -> tuple[float, float]:
        """(row, col) position of a map point (pixel centres at integer values)."""
        ox, oy, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = p[0] - ox, p[1] - oy
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        h = self.free.shape[0]
        return (h - ly / self.resolution - 0.5, lx / self.resolution - 0.5)


def _number(file: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(file, key, f"expected a finite number, got {value!r}")
    return float(value)


def _yaml(path: Path) -> dict[str, Any]:
    import yaml

    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(file, "file", f"cannot read it: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise ScenarioError(file, "yaml", "not UTF-8 text") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        at = f" at line {where.line + 1}" if where is not None else ""
        raise ScenarioError(file, "yaml", f"malformed YAML{at}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise ScenarioError(file, "yaml", "expected a mapping of keys (image, resolution, origin, ...)")
    for key in data:
        if key not in MAP_KEYS:
            raise ScenarioError(file, str(key), f"unknown key (a map_server map has {', '.join(MAP_KEYS)})")
    for key in ("image", "resolution", "origin"):
        if key not in data:
            raise ScenarioError(file, key, "missing required key")
    return data


def _pixels(file: str, image: Path, mode: str) -> np.ndarray:
    """(rows, cols, channels) float array of the image's values, 0-255."""
    from PIL import Image, UnidentifiedImageError

    if not image.is_file():
        raise ScenarioError(file, "image", f"{image}: no such file")
    try:
        with Image.open(image) as opened:
            opened.load()
            im: Image.Image = opened
            if im.mode == "P":
                im = im.convert("RGBA" if "transparency" in im.info else "RGB")
            elif im.mode == "1":
                im = im.convert("L")
            elif im.mode in ("I;16", "I;16B", "I"):  # 16-bit PGM: scale to 8 bits as map_server's 0-255
                arr16 = np.asarray(im, dtype=float)
                top = 65535.0 if arr16.max() > 255 else 255.0
                return (arr16 * 255.0 / top)[:, :, None]
            if im.mode not in ("L", "LA", "RGB", "RGBA"):
                raise ScenarioError(file, "image", f"{image}: unsupported pixel format {im.mode}")
            arr = np.asarray(im, dtype=float)
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise ScenarioError(file, "image", f"{image}: not a readable PGM/PNG image ({exc})") from None
    arr = arr.reshape(arr.shape[0], arr.shape[1], -1)
    if arr.shape[0] < 2 or arr.shape[1] < 2:
        raise ScenarioError(file, "image", f"{image}: {arr.shape[1]} x {arr.shape[0]} pixels, too small")
    # map_server averages every channel, but leaves the alpha channel out in scale and raw mode
    if arr.shape[2] in (2, 4) and mode != "trinary":
        arr = arr[:, :, :-1]
    return arr


def read_map(
    path: str | os.PathLike[str],
    *,
    free_thresh: float | None = None,
    occupied_thresh: float | None = None,
    resolution: float | None = None,
) -> OccupancyMap:
    """Read a map_server YAML and its image; the keyword arguments override the YAML's values."""
    path = Path(path)
    file = str(path)
    data = _yaml(path)
    for key, value in (
        ("free_thresh", free_thresh),
        ("occupied_thresh", occupied_thresh),
        ("resolution", resolution),
    ):
        if value is not None:
            data[key] = value
    if not isinstance(data["image"], str) or not data["image"]:
        raise ScenarioError(file, "image", f"expected a file name, got {data['image']!r}")
    res = _number(file, "resolution", data["resolution"])
    if res <= 0:
        raise ScenarioError(file, "resolution", f"must be greater than 0 (m per pixel), got {res:g}")
    origin = data["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise ScenarioError(file, "origin", f"expected [x, y, yaw], got {origin!r}")
    ox, oy, yaw = (_number(file, f"origin[{k}]", v) for k, v in enumerate(origin))
    negate = data.get("negate", _DEFAULTS["negate"])
    if negate not in (0, 1) or isinstance(negate, float):
        raise ScenarioError(file, "negate", f"expected 0 or 1, got {negate!r}")
    mode = data.get("mode", _DEFAULTS["mode"])
    if mode not in MODES:
        raise ScenarioError(file, "mode", f"unknown mode {mode!r} (expected trinary, scale or raw)")
    occ_t = _number(file, "occupied_thresh", data.get("occupied_thresh", _DEFAULTS["occupied_thresh"]))
    free_t = _number(file, "free_thresh", data.get("free_thresh", _DEFAULTS["free_thresh"]))
    for key, value in (("occupied_thresh", occ_t), ("free_thresh", free_t)):
        if not 0.0 <= value <= 1.0:
            raise ScenarioError(
                file, key, f"must be between 0 and 1 (an occupancy probability), got {value:g}"
            )
    if free_t > occ_t:
        raise ScenarioError(
            file, "free_thresh", f"{free_t:g} is above occupied_thresh {occ_t:g}: a cell would be both"
        )
    image = (path.parent / data["image"]) if not os.path.isabs(data["image"]) else Path(data["image"])
    values = _pixels(file, image, mode).mean(axis=2)
    if negate:
        values = 255.0 - values
    # raw: the value is the occupancy in percent, and above 100 (255 = -1) unknown
    occ = np.where(values <= 100.0, values / 100.0, np.inf) if mode == "raw" else (255.0 - values) / 255.0
    free = occ < free_t
    warnings = []
    if mode != "raw" and free_t > (255 - ROS_UNKNOWN_GREY) / 255 and free[values == ROS_UNKNOWN_GREY].any():
        count = int(np.count_nonzero(free & (values == ROS_UNKNOWN_GREY)))
        warnings.append(
            f"{file}: free_thresh {free_t:g} reads the {count} grey-{ROS_UNKNOWN_GREY} cells (map_saver's "
            f"'unknown', occupancy 0.196) as free; pass --free-thresh 0.196 to read them as unknown"
        )
    return OccupancyMap(
        file, image, res, (ox, oy, yaw), bool(negate), occ_t, free_t, mode, free, tuple(warnings)
    )


# --------------------------------------------------------------------------- polygonising


@dataclass(frozen=True)
class MapReport:
    """What an import made, for the user (all lengths in m, areas in m^2)."""

    source: str
    area: float  # free area of the polygon written
    pixel_area: float  # free area of the kept region on the map, cell by cell
    obstacles: int
    vertices: int  # boundary + obstacle vertices written
    vertices_traced: int  # before simplification
    specks: int  # obstacle specks smaller than a robot, filled
    tolerance: float  # the simplification tolerance that passed the passability check
    pinned: int  # traced vertices kept because they lie by a narrow passage
    bound_area: int
    narrowest: float | None  # narrowest passage a robot fits through, on the polygon written
    narrowest_at: Point | None
    narrowest_map: float | None  # the same on the map's own cells
    base: Point
    base_chosen: bool  # the base is the free point farthest from any wall
    warnings: tuple[str, ...] = ()

    def lines(self) -> list[str]:
        """The report as printed by `swarmphys import-map`."""
        where = f" at ({self.narrowest_at[0]:.2f}, {self.narrowest_at[1]:.2f})" if self.narrowest_at else ""
        narrow = (
            f"{self.narrowest:.2f} m{where} (on the map's cells {self.narrowest_map:.2f} m)"
            if self.narrowest is not None and self.narrowest_map is not None
            else "none (no passage narrows the floor)"
        )
        how = "farthest from any wall" if self.base_chosen else "given"
        return [
            *self.warnings,
            f"free area {self.area:.1f} m^2 (map cells {self.pixel_area:.1f} m^2), "
            f"area bound {self.bound_area} robots",
            f"{self.obstacles} obstacles, {self.vertices} vertices (traced {self.vertices_traced}, "
            f"simplified to {self.tolerance:.3g} m, {self.pinned} pinned by narrow passages), "
            f"{self.specks} specks smaller than a robot filled",
            f"narrowest passage kept: {narrow}",
            f"base station ({self.base[0]:.3f}, {self.base[1]:.3f}) ({how})",
        ]


@dataclass(frozen=True)
class MapImport:
    scenario: Scenario
    report: MapReport


def _clearance(free: np.ndarray, res: float) -> np.ndarray:
    """Distance (m) from each free cell's centre to the nearest wall cell's edge (0 on walls).

    Cells outside the image count as walls.
    """
    padded = np.pad(free, 1, constant_values=False)
    d = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    return np.where(free, (np.asarray(d) - 0.5) * res, 0.0)


_EIGHT = np.ones((3, 3), dtype=bool)


def _fill_specks(region: np.ndarray, max_cells: float) -> tuple[np.ndarray, int]:
    """region with every enclosed wall island of fewer than max_cells cells made free."""
    walls, n = ndimage.label(~region, structure=_EIGHT)
    if n == 0:
        return region, 0
    sizes = np.bincount(walls.ravel(), minlength=n + 1)
    border = np.unique(np.concatenate([walls[0], walls[-1], walls[:, 0], walls[:, -1]]))
    small = sizes < max_cells
    small[0] = False
    small[border] = False
    return region | small[walls], int(np.count_nonzero(small))


def _skeleton(region: np.ndarray) -> np.ndarray:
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


def _simplify(rings: list[np.ndarray], pinned: list[np.ndarray], tol: float) -> Polygon:
    """Douglas-Peucker (topology preserving, over all rings at once) that keeps pinned vertices."""
    chains: list[LineString] = []
    owners: list[int] = []
    for k, (ring, pin) in enumerate(zip(rings, pinned, strict=True)):
        idx = np.flatnonzero(pin)
        if idx.size == 0:
            chains.append(LineString(np.vstack([ring, ring[:1]])))
            owners.append(k)
            continue
        rolled = np.roll(ring, -idx[0], axis=0)
        cuts = [*(idx - idx[0]).tolist(), len(ring)]
        closed = np.vstack([rolled, rolled[:1]])
        for a, b in itertools.pairwise(cuts):
            chains.append(LineString(closed[a : b + 1]))
            owners.append(k)
    simple = shapely.simplify(MultiLineString(chains), tol, preserve_topology=True)
    parts = [np.asarray(g.coords) for g in shapely.get_parts(simple)]
    if len(parts) != len(chains):  # pragma: no cover - GEOS keeps one part per input line
        raise RuntimeError("simplification changed the number of chains")
    rebuilt: list[list[np.ndarray]] = [[] for _ in rings]
    for owner, coords in zip(owners, parts, strict=True):
        rebuilt[owner].append(coords[:-1])
    shells = [_drop_collinear(np.vstack(p)) for p in rebuilt]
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


def _components(reach: np.ndarray, min_cells: float) -> tuple[np.ndarray, set[int]]:
    labels, n = ndimage.label(reach, structure=_EIGHT)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    return labels, {k for k in range(1, n + 1) if sizes[k] >= min_cells}


def _seams(labels: np.ndarray, within: np.ndarray) -> np.ndarray:
    """Cells of `within` where the territories of different labels meet (each cell of `within`
    takes the label of its nearest labelled cell)."""
    seeds = within & (labels > 0)
    if not seeds.any():
        return within
    _, idx = ndimage.distance_transform_edt(~seeds, return_indices=True)
    owner = np.where(within, labels[idx[0], idx[1]], 0)
    hi = ndimage.maximum_filter(owner, footprint=_EIGHT, mode="constant", cval=0)
    lo = ndimage.minimum_filter(np.where(within, owner, np.iinfo(owner.dtype).max), footprint=_EIGHT)
    return within & (hi != lo)


def _passability_faults(before: np.ndarray, after: np.ndarray, min_cells: float) -> np.ndarray:
    """Where the regions robot centres can reach (cells with clearance >= R) are connected
    differently after than before: the overlaps of sizeable components must pair them one to one.
    Returns the cells to fix (empty when none): where a region was cut or joined, or a region
    that vanished or appeared."""
    l0, big0 = _components(before, min_cells)
    l1, big1 = _components(after, min_cells)
    both = (l0 > 0) & (l1 > 0)
    pairs = np.unique(np.column_stack([l0[both], l1[both]]), axis=0) if both.any() else np.zeros((0, 2), int)
    to1: dict[int, set[int]] = {}
    to0: dict[int, set[int]] = {}
    for a, b in pairs.tolist():
        to1.setdefault(a, set()).add(b)
        to0.setdefault(b, set()).add(a)
    faults = np.zeros(before.shape, dtype=bool)
    for a in big0:
        into = to1.get(a, set()) & big1
        if not into:  # a region robots could reach is gone
            faults |= l0 == a
        elif len(into) > 1:  # cut in two: where the parts' territories meet
            part = l0 == a
            faults |= _seams(np.where(np.isin(l1, list(into)), l1, 0), part)
    for b in big1:
        into = to0.get(b, set()) & big0
        if not into:
            faults |= l1 == b
        elif len(into) > 1:  # joined: a new passage
            part = l1 == b
            faults |= _seams(np.where(np.isin(l0, list(into)), l0, 0), part)
    return faults


def _narrowest(skel: np.ndarray, clear: np.ndarray, radius: float) -> tuple[float, tuple[int, int]] | None:
    """The narrowest passage robots fit through (the neck of smallest clearance >= R): its width
    and its cell."""
    necks = _necks(skel, clear, radius)
    if not len(necks):
        return None
    k = int(np.argmin(clear[necks[:, 0], necks[:, 1]]))
    r, c = necks[k]
    return 2.0 * float(clear[r, c]), (int(r), int(c))


_REPAIRS = 6  # rounds of pinning the vertices around passability faults, per tolerance


def _pin(tree: cKDTree, pinned: np.ndarray, cells: np.ndarray, reach: np.ndarray, res: float) -> None:
    """Mark the traced vertices within reach (m, per cell) of the given cells (row, col)."""
    if not len(cells):
        return
    hits = tree.query_ball_point(cells.astype(float), reach / res + 2.0)
    flat = [i for h in hits for i in h]
    pinned[np.asarray(flat, dtype=np.int64)] = True


def _simplified(
    rings: list[np.ndarray],
    region: np.ndarray,
    skel: np.ndarray,
    clear: np.ndarray,
    radius: float,
    tol: float,
    res: float,
) -> tuple[Polygon, int] | None:
    """The outline simplified to tol with the vertices around narrow passages pinned, and how
    many were pinned; None when no valid polygon with the same passability was found."""
    tree = cKDTree(np.vstack(rings))
    offsets = np.cumsum([0] + [len(r) for r in rings])
    before = clear >= radius
    robot_cells = math.pi * radius * radius / (res * res)
    # pin the vertices around every passage a move of tol could close
    necks = _necks(skel, clear, radius, radius + tol + res)
    pinned = np.zeros(int(offsets[-1]), dtype=bool)
    _pin(tree, pinned, necks, clear[necks[:, 0], necks[:, 1]], res)
    for _ in range(_REPAIRS):  # then pin around whatever the check still finds
        candidate = _simplify(rings, np.split(pinned, offsets[1:-1]), tol / res)
        if not candidate.is_valid:
            return None
        after = _clearance(rasterise(candidate, region.shape), res) >= radius
        faults = _passability_faults(before, after, robot_cells)
        if not faults.any():
            return candidate, int(pinned.sum())
        cells = np.argwhere(faults)
        _pin(tree, pinned, cells, np.full(len(cells), radius + tol), res)
    return None


def _base_cell(m: OccupancyMap, base: Point | None, clear: np.ndarray, radius: float) -> tuple[int, int]:
    if base is None:
        return (-1, -1)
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


def polygonise(
    m: OccupancyMap, radius: float, base: Point | None = None, tolerance: float | None = None
) -> tuple[Polygon, Point, MapReport]:
    """The free region holding the base as a simplified polygon (map frame), the base, a report.

    Without a base, the largest free region is kept and the base is its point farthest from
    any wall. The tolerance defaults to R.
    """
    res = m.resolution
    chosen = base is None
    if not m.free.any():
        raise ScenarioError(m.file, "image", "no free space: no cell has an occupancy below free_thresh")
    clear_all = _clearance(m.free, res)
    cell = _base_cell(m, base, clear_all, radius)
    labels, n = ndimage.label(m.free)
    if cell == (-1, -1):
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        sizes[0] = 0
        keep = int(np.argmax(sizes))
    else:
        keep = int(labels[cell])
    region = labels == keep
    robot_cells = math.pi * radius * radius / (res * res)
    region, specks = _fill_specks(region, robot_cells)
    clear = _clearance(region, res)
    if cell == (-1, -1):
        top = int(np.argmax(clear))
        cell = (top // region.shape[1], top % region.shape[1])
        if clear[cell] < radius:
            raise ScenarioError(
                m.file, "image", f"no free space a robot fits in: the widest spot leaves {clear[cell]:.3f} m"
            )
        base = tuple(round(float(v), 4) for v in m.to_map(np.array([cell]))[0])  # type: ignore[assignment]
    assert base is not None
    rings = outline(region)
    traced = sum(len(r) for r in rings)
    tol = radius if tolerance is None else tolerance
    poly = Polygon(rings[0], rings[1:])
    skel = _skeleton(region)
    simple = None
    while simple is None and tol >= res / 4:
        simple = _simplified(rings, region, skel, clear, radius, tol, res)
        if simple is None:
            tol /= 2
    poly, n_pinned = simple if simple is not None else (poly, traced)  # else the traced outline
    tol = tol if simple is not None else 0.0
    world = _to_map_polygon(m, poly)
    written = rasterise(poly, region.shape)
    narrow = _narrowest(_skeleton(written), _clearance(written, res), radius)
    narrow_map = _narrowest(skel, clear, radius)
    report = MapReport(
        source=m.file,
        area=float(world.area),
        pixel_area=float(region.sum()) * res * res,
        obstacles=len(world.interiors),
        vertices=len(world.exterior.coords) - 1 + sum(len(h.coords) - 1 for h in world.interiors),
        vertices_traced=traced,
        specks=specks,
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


def _point(m: OccupancyMap, cell: tuple[int, int]) -> Point:
    x, y = m.to_map(np.array([cell]))[0]
    return (float(x), float(y))


def _to_map_polygon(m: OccupancyMap, poly: Polygon) -> Polygon:
    def conv(coords: Any) -> np.ndarray:
        return m.to_map(np.asarray(coords)[:-1])

    out = Polygon(conv(poly.exterior.coords), [conv(h.coords) for h in poly.interiors])
    # 0.1 mm grid: short decimals in the file, and set_precision keeps the polygon valid
    snapped = shapely.set_precision(out, 1e-4)
    if isinstance(snapped, Polygon) and snapped.is_valid and not snapped.is_empty:
        return snapped
    return out  # pragma: no cover - snapping a valid polygon keeps it valid


_NAME_BAD = re.compile(r"[^A-Za-z0-9._-]+")


def _default_name(path: Path) -> str:
    stem = path.stem if path.stem.lower() not in ("map", "") else path.resolve().parent.name
    return _NAME_BAD.sub("-", stem).strip("-") or "map"


def import_map(
    path: str | os.PathLike[str],
    *,
    radius: float = DEFAULT_RADIUS,
    visibility: float = DEFAULT_VISIBILITY,
    base: Point | None = None,
    name: str | None = None,
    description: str | None = None,
    free_thresh: float | None = None,
    occupied_thresh: float | None = None,
    resolution: float | None = None,
    tolerance: float | None = None,
) -> MapImport:
    """A map file as a validated Scenario (map frame, one base station) and what the import did."""
    path = Path(path)
    if not (isinstance(radius, int | float) and radius > 0 and math.isfinite(radius)):
        raise ScenarioError(str(path), "robot.radius", f"must be greater than 0, got {radius!r}")
    m = read_map(path, free_thresh=free_thresh, occupied_thresh=occupied_thresh, resolution=resolution)
    poly, where, report = polygonise(m, float(radius), base, tolerance)
    scn = Scenario(
        name=name or _default_name(path),
        description=description
        or f"{path.parent.name}/{path.name}: ROS map, {report.area:.0f} m^2 free, R = {radius:g}",
        boundary=tuple((float(x), float(y)) for x, y in poly.exterior.coords[:-1]),
        obstacles=tuple(tuple((float(x), float(y)) for x, y in h.coords[:-1]) for h in poly.interiors),
        base_stations=(where,),
        robot=RobotSpec(float(radius), float(visibility)),
        source=str(path),
    )
    scn = validate(scn)
    report = replace(report, bound_area=area_bound(report.area, float(visibility)))
    return MapImport(scn, report)


def load_map(
    path: str | os.PathLike[str],
    *,
    radius: float = DEFAULT_RADIUS,
    visibility: float = DEFAULT_VISIBILITY,
    base: Point | None = None,
    **overrides: Any,
) -> Scenario:
    """A map_server map (YAML + image) as a Scenario; keyword overrides as for load_scenario
    (seed=, rules=, max_robots=, ...). See :func:`import_map` for the report."""
    map_keys = {"name", "description", "free_thresh", "occupied_thresh", "resolution", "tolerance"}
    scn = import_map(
        path,
        radius=radius,
        visibility=visibility,
        base=base,
        **{k: v for k, v in overrides.items() if k in map_keys},
    ).scenario
    rest = {k: v for k, v in overrides.items() if k not in map_keys and v is not None}
    return scn.with_overrides(**rest) if rest else scn
