"""The fast paths of the end-of-run assessment give exactly the answers of the plain ones: the
STRtree sight test against testing every wall, the stand points picked along the outline
against interpolating all of it, the unclipped hexagonality against the clipped cells'."""

from __future__ import annotations

import math
from unittest import mock

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

from swarmphys.analysis import metrics
from swarmphys.analysis.metrics import WallIndex, _blocked
from swarmphys.analysis.reach import _along, _grid_points, _stand_points
from swarmphys.analysis.voronoi import hexagonality, network_hexagonality, voronoi_cells
from swarmphys.scenario.spec import RobotSpec, Scenario

_GRID = st.integers(0, 12)  # small integers: the sight formula is exact, and touches are many
_SEGMENT = st.tuples(_GRID, _GRID, _GRID, _GRID)
_XY = st.floats(-1.0, 13.0, allow_nan=False)
_FLOAT_SEGMENT = st.tuples(_XY, _XY, _XY, _XY)


def _ends(segs: list[tuple[float, float, float, float]]) -> tuple[np.ndarray, np.ndarray]:
    arr = np.asarray(segs, dtype=float).reshape(-1, 4)
    return arr[:, :2], arr[:, 2:]


@settings(max_examples=60, deadline=None)
@given(
    walls=st.lists(_SEGMENT, min_size=metrics._FEW_WALLS + 1, max_size=120),
    lines=st.lists(st.one_of(_SEGMENT, _FLOAT_SEGMENT), min_size=1, max_size=60),
    per_query=st.integers(1, 9),
)
def test_the_wall_index_blocks_exactly_the_lines_every_wall_blocks(walls, lines, per_query) -> None:
    """Catches a pruned wall that blocks (a box test too tight, or a batch's hits written to the
    wrong lines): with walls and lines on a small integer grid (walls meeting lines end on, at
    their ends, along them) and anywhere, the STRtree test, in batches of a few lines, blocks
    exactly the lines that testing every wall blocks."""
    a, b = _ends(walls)
    p, q = _ends(lines)
    index = WallIndex(a, b, 1e-9 * 14.0)
    assert index.tree is not None  # more than a few walls: the tree is used
    with mock.patch.object(metrics, "_LINES", per_query):
        got = index.blocked(p, q)
    np.testing.assert_array_equal(got, _blocked(p, q, a, b))


def test_a_few_walls_are_all_tested_and_the_tree_agrees() -> None:
    """Catches the two ways of testing walls parting: a comb of barriers over a line fan, once
    with few walls (all tested) and once padded past the tree threshold with far walls."""
    a = np.array([[2.0 + k, 0.0] for k in range(8)])
    b = np.array([[2.0 + k, 3.0 + 0.5 * k] for k in range(8)])
    ang = np.linspace(0.0, math.pi, 50)
    p = np.tile([6.0, 5.0], (50, 1))
    q = p + 6.0 * np.column_stack([np.cos(ang), -np.sin(ang)])
    few = WallIndex(a, b, 1e-8)
    assert few.tree is None
    far = np.array([[100.0 + k, 100.0] for k in range(metrics._FEW_WALLS)])
    many = WallIndex(np.vstack([a, far]), np.vstack([b, far + 0.5]), 1e-8)
    expected = _blocked(p, q, a, b)
    assert 0 < expected.sum() < len(p)
    np.testing.assert_array_equal(few.blocked(p, q), expected)
    np.testing.assert_array_equal(many.blocked(p, q), expected)


@settings(max_examples=60, deadline=None)
@given(
    pts=st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=2, max_size=12),
    fractions=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20),
)
def test_points_along_a_polyline_are_where_shapely_puts_them(pts, fractions) -> None:
    """Catches a wrong segment or fraction in the numpy estimate of points along a line (it
    picks which outline points shapely is asked for): it agrees with shapely to 1e-9, repeated
    vertices (segments of no length) and both ends included."""
    coords = np.asarray(pts, dtype=float)
    line = shapely.linestrings(coords)
    dist = np.asarray(fractions) * line.length
    expected = shapely.get_coordinates(shapely.line_interpolate_point(line, dist))
    np.testing.assert_allclose(_along(coords, dist), expected, atol=1e-9)


def _all_outline_stand_points(region: Polygon, spacing: float, near: np.ndarray, r_v: float) -> np.ndarray:
    """The stand points as first written (the oracle): the grid inside the region, then every
    outline point, all of them interpolated by shapely, then those within r_v of a near point
    (the grid is the module's: the pick along the outline is what is tested)."""
    pts = _grid_points(region, spacing, near, r_v)
    for line in shapely.get_parts(region.boundary):
        n = max(2, math.ceil(line.length / spacing) + 1)
        dist = np.linspace(0, line.length, n)
        pts.append(shapely.get_coordinates(shapely.line_interpolate_point(line, dist)))
    allp = np.vstack(pts)
    d, _ = cKDTree(near).query(allp, distance_upper_bound=r_v)
    return allp[np.isfinite(d)]


_BOX = st.tuples(st.floats(0, 18), st.floats(0, 18), st.floats(0.3, 6), st.floats(0.3, 6))


@settings(max_examples=40, deadline=None)
@given(
    rooms=st.lists(_BOX, min_size=1, max_size=5),
    pillars=st.lists(_BOX, max_size=4),
    near=st.lists(st.tuples(st.floats(-2, 26), st.floats(-2, 26)), min_size=1, max_size=6),
    r_v=st.floats(0.5, 4.0),
)
def test_stand_points_are_those_of_the_whole_outline(rooms, pillars, near, r_v) -> None:
    """Catches an outline point within r_v of a point to be seen left out by the pick along the
    outline: over unions of rooms with pillars cut out, the stand points are exactly (same
    points, same order) those of interpolating the whole outline and keeping the near ones."""
    region = unary_union([box(x, y, x + w, y + h) for x, y, w, h in rooms])
    if pillars:
        region = region.difference(unary_union([box(x, y, x + w / 3, y + h / 3) for x, y, w, h in pillars]))
    if region.is_empty or region.geom_type not in ("Polygon", "MultiPolygon"):
        return
    pts = np.asarray(near, dtype=float)
    got = _stand_points(region, r_v / 10, pts, r_v)
    np.testing.assert_array_equal(got, _all_outline_stand_points(region, r_v / 10, pts, r_v))


_ROOM = Scenario(
    name="room",
    boundary=((0.0, 0.0), (8.0, 0.0), (8.0, 5.0), (0.0, 5.0)),
    base_stations=((1.0, 1.0),),
    robot=RobotSpec(0.1, 1.0),
    obstacles=(((3.0, 2.0), (4.5, 2.0), (4.5, 3.0), (3.0, 3.0)),),
)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(0, 120), st.sampled_from([0.0, 0.1, 0.3]))
def test_hexagonality_without_clipping_is_that_of_the_clipped_cells(seed, n, min_edge) -> None:
    """Catches the assessment's hexagonality parting from the pictures' (cells clipped to free
    space): for none, one or up to 120 robots scattered round a pillar (cells of 3 to 8 sides),
    the two are equal (None included)."""
    pts = np.random.default_rng(seed).uniform((0.1, 0.1), (7.9, 4.9), size=(n, 2))
    expected = hexagonality(voronoi_cells(_ROOM, pts, min_edge))
    assert network_hexagonality(_ROOM, pts, min_edge_fraction=min_edge) == expected
