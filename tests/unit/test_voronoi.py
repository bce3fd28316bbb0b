"""Voronoi cells clipped to free space and hexagonality, against hand-built lattices."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point

from swarmphys.analysis.voronoi import hexagonality, voronoi_cells
from swarmphys.scenario.spec import RobotSpec, Scenario


def _room(w: float, h: float, obstacles: tuple = ()) -> Scenario:
    return Scenario(
        name="room",
        boundary=((0.0, 0.0), (w, 0.0), (w, h), (0.0, h)),
        base_stations=((w / 2, h / 2),),
        robot=RobotSpec(0.1, 1.0),
        obstacles=obstacles,
    )


def _hex_lattice(w: float, h: float, d: float) -> np.ndarray:
    pts = []
    row = 0
    y = d / 2
    while y < h:
        x = d / 2 + (d / 2 if row % 2 else 0.0)
        while x < w:
            pts.append((x, y))
            x += d
        y += d * math.sqrt(3) / 2
        row += 1
    return np.array(pts)


def test_hexagonal_lattice_interior_cells_are_all_hexagons() -> None:
    scn = _room(20, 20)
    pts = _hex_lattice(20, 20, 1.0)
    cells = voronoi_cells(scn, pts)
    # a robot two spacings from every wall has its six lattice neighbours: a regular hexagon of
    # area sqrt(3)/2 (unit spacing)
    deep = [c for c in cells if (pts[c.index] > 2).all() and (pts[c.index] < 18).all()]
    assert len(deep) > 250
    assert all(c.interior and c.sides == 6 for c in deep)
    assert all(c.polygon.area == pytest.approx(math.sqrt(3) / 2, rel=1e-9) for c in deep)
    # cells by the walls may be cut or irregular, but most interior ones are still hexagons
    assert 0.9 < hexagonality(cells) < 1.0


def test_square_lattice_has_no_hexagons() -> None:
    scn = _room(10, 10)
    xs = np.arange(0.5, 10, 1.0)
    pts = np.array([(x, y) for x in xs for y in xs])
    cells = voronoi_cells(scn, pts)
    assert hexagonality(cells) == 0.0
    assert {c.sides for c in cells if c.interior} == {4}


def _sides_by_brute_force(pts: np.ndarray) -> dict[int, int]:
    """Sides of each point's Voronoi cell longer than a tenth of the median nearest-neighbour
    spacing (the documented rule), from scipy's ridges and a pairwise-distance spacing."""
    from scipy.spatial import Voronoi

    d = np.sqrt(((pts[:, None] - pts[None]) ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    spacing = float(np.median(d.min(axis=1)))
    vor = Voronoi(pts)
    sides: dict[int, int] = {}
    for (a, b), rv in zip(vor.ridge_points, vor.ridge_vertices, strict=True):
        if -1 not in rv and math.dist(vor.vertices[rv[0]], vor.vertices[rv[1]]) > 0.1 * spacing:
            sides[a] = sides.get(a, 0) + 1
            sides[b] = sides.get(b, 0) + 1
    return sides


@pytest.mark.parametrize("scale", [1.0, 10.0, 0.1])
def test_short_edges_are_not_sides_on_a_jittered_square_lattice(scale: float) -> None:
    """Catches a minimum edge that moved (0.05 or 0.15 of the spacing instead of 0.1), that is
    not scaled by the spacing, or that is gone: a perfect lattice hides all three, because its
    Voronoi vertices where four cells meet give edges of exactly zero length. Jittered by 5 % of
    the spacing, those vertices split into short edges around the threshold."""
    rng = np.random.default_rng(1)
    xs = np.arange(0.5, 10, 1.0)
    pts = (np.array([(x, y) for x in xs for y in xs]) + rng.normal(0.0, 0.05, (100, 2))) * scale
    cells = voronoi_cells(_room(10 * scale, 10 * scale), pts)
    oracle = _sides_by_brute_force(pts)
    inner = [c for c in cells if c.interior]
    assert len(inner) == 64
    assert all(c.sides == oracle[c.index] for c in inner)
    assert sum(c.sides != 4 for c in inner) >= 10  # some short edges are long enough to count


def test_cells_tile_free_space_around_an_obstacle() -> None:
    scn = _room(10, 10, obstacles=(((4.0, 4.0), (6.0, 4.0), (6.0, 6.0), (4.0, 6.0)),))
    rng = np.random.default_rng(0)
    pts = rng.uniform(0.2, 9.8, size=(60, 2))
    pts = pts[~((pts > 4).all(axis=1) & (pts < 6).all(axis=1))]
    cells = voronoi_cells(scn, pts)
    assert sum(c.polygon.area for c in cells) == pytest.approx(100.0 - 4.0, rel=1e-9)


def test_no_interior_cell_gives_none() -> None:
    cells = voronoi_cells(_room(4, 4), np.array([[1.0, 1.0], [3.0, 3.0]]))
    assert hexagonality(cells) is None and len(cells) == 2


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(0.1, 7.9), st.floats(0.1, 4.9)), min_size=2, max_size=40, unique=True))
def test_cells_partition_the_room(points) -> None:
    scn = _room(8, 5)
    pts = np.array(points)
    if len(np.unique(np.round(pts, 6), axis=0)) < len(pts):
        return
    cells = voronoi_cells(scn, pts)
    assert sum(c.polygon.area for c in cells) == pytest.approx(40.0, rel=1e-6)
    for c in cells:  # each robot lies in its own cell
        assert c.polygon.buffer(1e-9).contains(Point(pts[c.index]))


def test_one_robot_owns_the_whole_floor_and_no_interior_cell() -> None:
    """Catches a lone robot's cell counted as interior (a hexagonality of 0 instead of none):
    its cell is the floor itself, which every wall cuts."""
    scn = _room(6, 4)
    cells = voronoi_cells(scn, np.array([[2.0, 1.0]]))
    assert len(cells) == 1 and not cells[0].interior
    assert cells[0].polygon.area == pytest.approx(24.0)
    assert hexagonality(cells) is None
    assert voronoi_cells(scn, np.zeros((0, 2))) == []


def test_cells_partition_a_room_far_from_the_origin() -> None:
    """Catches far points that do not surround the floor (placed round the wrong centre): a
    room a kilometre from the origin is still tiled by its robots' cells."""
    scn = Scenario(
        name="far", boundary=((1000.0, 2000.0), (1008.0, 2000.0), (1008.0, 2005.0), (1000.0, 2005.0)),
        base_stations=((1004.0, 2002.5),), robot=RobotSpec(0.1, 1.0),
    )  # fmt: skip
    rng = np.random.default_rng(3)
    pts = np.column_stack([rng.uniform(1000.2, 1007.8, 30), rng.uniform(2000.2, 2004.8, 30)])
    cells = voronoi_cells(scn, pts)
    assert sum(c.polygon.area for c in cells) == pytest.approx(40.0, rel=1e-6)
    for c in cells:
        assert c.polygon.buffer(1e-6).contains(Point(pts[c.index]))
