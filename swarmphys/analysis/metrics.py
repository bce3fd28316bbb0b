"""Ground-truth metrics of a deployment: free space, line-of-sight coverage, the chapter 5 bounds,
and geometric sanity checks (overlaps, wall clearance, containment).

Everything here works on true positions and the scenario geometry only; no algorithm state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypedDict

import numpy as np
import shapely
from scipy.spatial import cKDTree
from shapely.geometry import MultiPolygon, Polygon
from shapely.ops import unary_union

from swarmphys.scenario.spec import Scenario

__all__ = [
    "MAX_SAMPLES",
    "Bounds",
    "CoverageReport",
    "CoverageTracker",
    "all_inside",
    "area_bound",
    "bounds",
    "coverage_fraction",
    "coverage_report",
    "free_space",
    "min_pair_gap",
    "min_wall_clearance",
    "n_m",
    "n_m_rect",
    "n_mc",
    "n_mc_rect",
    "no_overlaps",
    "rectangle_dims",
    "sample_grid",
    "uncovered_points",
    "visible",
    "wall_distances",
]

MAX_SAMPLES = 250_000  # cap on the grid cells over the free-space bounding box
_CHUNK = 1 << 20  # elements per (pairs x walls) block in the line-of-sight test
_LINES = 1 << 13  # sight lines per STRtree query
_FEW_WALLS = 64  # up to this many walls a sight line is tested against all of them
_EPS = 1e-9  # relative slack for ceil / floor of the bound formulas


# --------------------------------------------------------------------------- geometry


def free_space(scn: Scenario) -> Polygon | MultiPolygon:
    """Inside the boundary and outside every obstacle (obstacles may overlap each other or the boundary)."""
    region = Polygon(scn.boundary)
    if not scn.obstacles:
        return region
    free = region.difference(unary_union([Polygon(p) for p in scn.obstacles]))
    assert isinstance(free, Polygon | MultiPolygon), free.geom_type  # validate() refuses anything else
    return free


def _walls_array(scn: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Wall segments as two (w, 2) arrays of end points A and B."""
    segs = scn.walls()
    if not segs:
        return np.zeros((0, 2)), np.zeros((0, 2))
    arr = np.asarray(segs, dtype=float).reshape(-1, 2, 2)
    return arr[:, 0], arr[:, 1]


def _as_points(positions: Any) -> np.ndarray:
    """positions as a float (n, 2) array (an empty input gives shape (0, 2))."""
    pts = np.asarray(positions, dtype=float)
    if pts.size == 0:
        return np.zeros((0, 2))
    return pts.reshape(-1, 2)


def _point_segment_distances(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n, w) distances from every point to every segment [a_k, b_k]."""
    ab = b - a  # (w, 2)
    len2 = np.einsum("ij,ij->i", ab, ab)
    len2 = np.where(len2 > 0, len2, 1.0)
    ap = pts[:, None, :] - a[None, :, :]  # (n, w, 2)
    t = np.clip(np.einsum("nwj,wj->nw", ap, ab) / len2, 0.0, 1.0)
    d = ap - t[..., None] * ab[None, :, :]
    return np.sqrt(np.einsum("nwj,nwj->nw", d, d))


def _crosses(
    px: np.ndarray,
    py: np.ndarray,
    qx: np.ndarray,
    qy: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
    bx: np.ndarray,
    by: np.ndarray,
) -> np.ndarray:
    """Elementwise (numpy broadcasting): sight line p q meets wall a b at a point strictly
    between p and q. The one formula of every sight test, so each gives the same answer."""
    ex, ey = bx - ax, by - ay  # wall directions
    d1 = ex * (py - ay) - ey * (px - ax)  # side of p w.r.t. the wall line
    d2 = ex * (qy - ay) - ey * (qx - ax)
    fx, fy = qx - px, qy - py
    d3 = fx * (ay - py) - fy * (ax - px)  # side of a w.r.t. the sight line
    d4 = fx * (by - py) - fy * (bx - px)
    return (d1 * d2 < 0) & (d3 * d4 <= 0)


def _blocked(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(m,) bool: segment p_i q_i meets some wall a_k b_k at a point strictly between p_i and q_i.

    Grazing a wall end point counts as blocked; a wall collinear with the sight line does not.
    """
    m, w = len(p), len(a)
    out = np.zeros(m, dtype=bool)
    if m == 0 or w == 0:
        return out
    step = max(1, _CHUNK // w)
    for s in range(0, m, step):
        pc, qc = p[s : s + step, None, :], q[s : s + step, None, :]  # (step, 1, 2) against (w, 2)
        hit = _crosses(pc[..., 0], pc[..., 1], qc[..., 0], qc[..., 1], a[:, 0], a[:, 1], b[:, 0], b[:, 1])
        out[s : s + step] = hit.any(axis=1)
    return out


class WallIndex:
    """The walls in an STRtree, for many sight lines at once: a line is tested (by the formula
    of :func:`_blocked`) only against the walls whose bounding box meets its own, widened by
    `margin` (far more than the formula's rounding error). A wall outside cannot meet the line;
    the formula could pass it by rounding alone, when it is collinear with the line."""

    def __init__(self, a: np.ndarray, b: np.ndarray, margin: float) -> None:
        self.a, self.b, self.margin = a, b, margin
        # x and y of both ends, each contiguous: picking candidates from them is cheap
        self.ends = [np.ascontiguousarray(c) for c in (a[:, 0], a[:, 1], b[:, 0], b[:, 1])]
        self.tree: shapely.STRtree | None = None  # few walls: testing them all is cheaper than boxes
        if len(a) > _FEW_WALLS:
            self.tree = shapely.STRtree(np.asarray(shapely.linestrings(np.stack([a, b], axis=1))))

    def blocked(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(m,) bool: segment p_i q_i meets some wall strictly between p_i and q_i."""
        if self.tree is None:
            return _blocked(p, q, self.a, self.b)
        out = np.zeros(len(p), dtype=bool)
        for s in range(0, len(p), _LINES):
            pc, qc = p[s : s + _LINES], q[s : s + _LINES]
            lo, hi = np.minimum(pc, qc) - self.margin, np.maximum(pc, qc) + self.margin
            # a box of finite corners divides nothing, but GEOS can leave a spurious
            # divide-by-zero flag, which numpy reports as a warning: ignored here alone
            with np.errstate(divide="ignore"):
                boxes = shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])
            line, wall = self.tree.query(boxes)
            sight = [np.ascontiguousarray(c).take(line) for c in (pc[:, 0], pc[:, 1], qc[:, 0], qc[:, 1])]
            hit = _crosses(*sight, *(c.take(wall) for c in self.ends))
            out[s + line[hit]] = True
        return out


# --------------------------------------------------------------------------- coverage


@dataclass(frozen=True)
class CoverageReport:
    """Sampled coverage: the covered fraction, the uncovered sample points and the grid used."""

    fraction: float
    uncovered: np.ndarray  # (k, 2) sample points (cell centres) that no robot sees
    cell: float  # grid cell size actually used
    n_samples: int  # sample points inside free space


def sample_grid(
    region: Polygon | MultiPolygon, cell: float, max_points: int = MAX_SAMPLES
) -> tuple[np.ndarray, float]:
    """Cell centres of a square grid over region's bounding box that lie inside region, and the cell size.

    The cell grows when the bounding box would hold more than max_points cells.
    """
    if region.is_empty:
        return np.zeros((0, 2)), cell
    minx, miny, maxx, maxy = region.bounds
    w, h = maxx - minx, maxy - miny
    if w * h > 0:
        cell = max(cell, math.sqrt(w * h / max_points))
    while math.ceil(w / cell) * math.ceil(h / cell) > max_points:
        cell *= 1.001
    nx, ny = max(1, math.ceil(w / cell)), max(1, math.ceil(h / cell))
    xs = minx + cell * (np.arange(nx) + 0.5)
    ys = miny + cell * (np.arange(ny) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    gx, gy = gx.ravel(), gy.ravel()
    shapely.prepare(region)
    keep = shapely.contains_xy(region, gx, gy)
    return np.column_stack([gx[keep], gy[keep]]), cell


def _seen(samples: np.ndarray, tree: cKDTree, robots: np.ndarray, r_v: float, walls: WallIndex) -> np.ndarray:
    """(s,) bool: sample sees a robot within r_v; candidates are tried nearest first, k growing 4x
    per round, each candidate rank for every open sample at once."""
    n = len(robots)
    seen = np.zeros(len(samples), dtype=bool)
    active = np.arange(len(samples))
    k, done_cols = 4, 0
    while active.size:
        k_eff = min(k, n)
        d_raw, i_raw = tree.query(samples[active], k=k_eff, distance_upper_bound=r_v)
        dist = np.asarray(d_raw).reshape(len(active), k_eff)
        idx = np.asarray(i_raw).reshape(len(active), k_eff)
        open_ = np.ones(len(active), dtype=bool)
        for j in range(done_cols, k_eff):
            cand = open_ & np.isfinite(dist[:, j])
            if not cand.any():
                break
            rows = np.flatnonzero(cand)
            ok = ~walls.blocked(samples[active[rows]], robots[idx[rows, j]])
            seen[active[rows[ok]]] = True
            open_[rows[ok]] = False
        # still unseen and every queried candidate was real: there may be more, farther ones
        more = open_ & np.isfinite(dist[:, -1])
        if k_eff == n or not more.any():
            break
        active, done_cols, k = active[more], k_eff, k * 4
    return seen


def visible(scn: Scenario, samples: np.ndarray, robots: Any) -> np.ndarray:
    """(s,) bool: the sample point lies within r_v of some robot with no wall strictly between."""
    samples = _as_points(samples)
    robots = _as_points(robots)
    if len(samples) == 0 or len(robots) == 0:
        return np.zeros(len(samples), dtype=bool)
    a, b = _walls_array(scn)
    # a wall whose box is this far from a sight line's box cannot meet it, rounding included
    extent = max(float(np.abs(x).max(initial=0.0)) for x in (samples, robots, a, b))
    walls = WallIndex(a, b, 1e-9 * (1.0 + extent))
    return _seen(samples, cKDTree(robots), robots, scn.robot.visibility, walls)


def coverage_report(
    scn: Scenario,
    positions: Any,
    resolution: float | None = None,
    free: Polygon | MultiPolygon | None = None,
) -> CoverageReport:
    """Coverage with line of sight (see coverage_fraction), plus the uncovered sample points;
    `free` is the scenario's free space if at hand."""
    r_v = scn.robot.visibility
    free = free_space(scn) if free is None else free
    samples, cell = sample_grid(free, resolution if resolution else r_v / 25)
    if len(samples) == 0:
        return CoverageReport(0.0, samples, cell, 0)
    seen = visible(scn, samples, positions)
    return CoverageReport(float(seen.mean()), samples[~seen], cell, len(samples))


def coverage_fraction(scn: Scenario, positions: Any, resolution: float | None = None) -> float:
    """Fraction of free space within visibility of some robot with no wall strictly between
    (robots never occlude).

    Sampled at cell centres of a grid (default cell visibility/25, enlarged so at most
    MAX_SAMPLES=250k cells).
    """
    return coverage_report(scn, positions, resolution).fraction


class CoverageTracker:
    """Coverage so far, robot by robot: each robot added marks the samples within r_v of it that
    it sees past the walls. The same sight rule as :func:`coverage_fraction`, for a live
    caption: adding a robot costs the samples around it, not the whole floor."""

    def __init__(self, scn: Scenario, resolution: float | None = None) -> None:
        self.r_v = scn.robot.visibility
        self.samples, self.cell = sample_grid(free_space(scn), resolution if resolution else self.r_v / 25)
        self.seen = np.zeros(len(self.samples), dtype=bool)
        self._tree = cKDTree(self.samples) if len(self.samples) else None
        self._a, self._b = _walls_array(scn)

    def add(self, position: tuple[float, float]) -> None:
        """A robot at ``position``: what it sees is covered from now on."""
        if self._tree is None:
            return
        idx = np.asarray(self._tree.query_ball_point(position, self.r_v), dtype=np.int64)
        idx = idx[~self.seen[idx]]
        if not idx.size:
            return
        p = np.asarray(position, dtype=float).reshape(1, 2)
        a, b = self._a, self._b
        if len(a):  # only walls within r_v can block a sight line of length <= r_v
            near = _point_segment_distances(p, a, b)[0] <= self.r_v
            a, b = a[near], b[near]
        ok = ~_blocked(self.samples[idx], np.repeat(p, idx.size, axis=0), a, b)
        self.seen[idx[ok]] = True

    @property
    def fraction(self) -> float:
        return float(self.seen.mean()) if self.seen.size else 0.0


def uncovered_points(scn: Scenario, positions: Any, resolution: float | None = None) -> np.ndarray:
    """(k, 2) sample points of free space that no robot sees (for pictures)."""
    return coverage_report(scn, positions, resolution).uncovered


# --------------------------------------------------------------------------- bounds (chapter 5)


def _ceil(x: float) -> int:
    """ceil, forgiving float noise just above an integer."""
    return math.ceil(x - _EPS * max(1.0, abs(x)))


def _floor(x: float) -> int:
    """floor, forgiving float noise just below an integer."""
    return math.floor(x + _EPS * max(1.0, abs(x)))


def n_m(a: float, b: float, r: float) -> int:
    """Eq. 5.1 for one orientation: robots for optimal (not necessarily connected) coverage of a x b."""
    if r <= 0:
        raise ValueError("r must be positive")
    if a > r and b > r:
        return _ceil((2 * a + r) / (3 * r)) * _ceil(b / (math.sqrt(3) * r)) - 1
    if a > r:
        return _ceil(a / math.sqrt(4 * r * r - b * b))
    if b > r:
        return _ceil(b / math.sqrt(4 * r * r - a * a))
    return 1


def n_mc(a: float, b: float, r: float) -> int:
    """Eq. 5.2 for one orientation: robots for optimal connected coverage of a x b."""
    if r <= 0:
        raise ValueError("r must be positive")
    if a > r and b > r:
        # eq. 5.2 prints the first bracket as a floor; only a ceiling reproduces the thesis's
        # worked examples (99.17 x 65.2236, r = 10 -> 67 and 64; 25 x 20, r = 5 -> 21)
        return _ceil((2 * a - math.sqrt(3) * r) / (math.sqrt(3) * r)) * _floor(b / r) + 1
    if a > r:
        return _floor(a / r)
    if b > r:
        return _floor(b / r)
    return 1


def n_m_rect(a: float, b: float, r: float) -> int:
    """N_M of eq. 5.1: the smaller of both orientations."""
    return min(n_m(a, b, r), n_m(b, a, r))


def n_mc_rect(a: float, b: float, r: float) -> int:
    """N_MC of eq. 5.2: the smaller of both orientations."""
    return min(n_mc(a, b, r), n_mc(b, a, r))


def area_bound(area: float, r: float) -> int:
    """Approximate connected bound floor(2A / (sqrt(3) r^2)) (Ñ_MC of chapter 5), at least 1."""
    return max(1, _floor(2 * area / (math.sqrt(3) * r * r)))


def rectangle_dims(scn: Scenario, rel_tol: float = 1e-9) -> tuple[float, float] | None:
    """(a, b) when free space is an axis-aligned rectangle and there are no barriers, else None."""
    if scn.barriers:
        return None
    free = free_space(scn)
    if free.geom_type != "Polygon" or free.is_empty or free.interiors:
        return None
    minx, miny, maxx, maxy = free.bounds
    box_area = (maxx - minx) * (maxy - miny)
    if box_area <= 0 or abs(free.area - box_area) > rel_tol * box_area:
        return None
    return (maxx - minx, maxy - miny)


class Bounds(TypedDict):
    """The chapter 5 figures of a floor (see :func:`bounds`)."""

    bound_n_m: int | None
    bound_n_mc: int
    bound_area: int
    free_area: float


def bounds(scn: Scenario) -> Bounds:
    """Chapter 5 bounds with r = visibility: bound_n_m (rectangles only, else None), bound_n_mc,
    bound_area, free_area.

    bound_n_mc is eq. 5.2 for a rectangle and the area bound for any other floor.
    """
    r = scn.robot.visibility
    area = free_space(scn).area
    dims = rectangle_dims(scn)
    b_area = area_bound(area, r)
    return Bounds(
        bound_n_m=n_m_rect(*dims, r) if dims else None,
        bound_n_mc=n_mc_rect(*dims, r) if dims else b_area,
        bound_area=b_area,
        free_area=area,
    )


# --------------------------------------------------------------------------- sanity checks


def min_pair_gap(positions: Any, radius: float) -> float:
    """Smallest centre distance minus 2R over all pairs (negative means overlap); inf for < 2 robots."""
    pts = _as_points(positions)
    if len(pts) < 2:
        return math.inf
    dist, _ = cKDTree(pts).query(pts, k=2)
    return float(np.asarray(dist)[:, 1].min() - 2 * radius)


def no_overlaps(positions: Any, radius: float, tol: float = 1e-9) -> bool:
    """True when no two bodies of radius R overlap by more than tol."""
    return min_pair_gap(positions, radius) >= -tol


def wall_distances(scn: Scenario, positions: Any) -> np.ndarray:
    """(n,) distance from each centre to its nearest wall segment."""
    pts = _as_points(positions)
    a, b = _walls_array(scn)
    if len(pts) == 0 or len(a) == 0:
        return np.full(len(pts), math.inf)
    step = max(1, _CHUNK // len(a))
    return np.concatenate(
        [_point_segment_distances(pts[s : s + step], a, b).min(axis=1) for s in range(0, len(pts), step)]
    )


def min_wall_clearance(scn: Scenario, positions: Any) -> float:
    """Smallest distance from a robot centre to a wall (compare with R); inf without robots."""
    d = wall_distances(scn, positions)
    return float(d.min()) if d.size else math.inf


def all_inside(scn: Scenario, positions: Any) -> bool:
    """True when every centre lies strictly inside free space."""
    pts = _as_points(positions)
    if len(pts) == 0:
        return True
    free = free_space(scn)
    shapely.prepare(free)
    return bool(shapely.contains_xy(free, pts[:, 0], pts[:, 1]).all())
